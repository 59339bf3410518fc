# Coupled validation cases (issue 4): minutes to tens of minutes each on 2 cores, so they carry the
# opt-in label `validation_long` and the default test preset leaves them out. Run them with
# `ctest --preset validation-long` (or `ctest --test-dir build -L validation_long`).

# One coupled job of a case as a ctest fixture: `wavestrike run cases/CASE --out runs/NAME` under a job timeout
# of JOB_TIMEOUT s (ctest's own is 100 s more), serial (it takes both cores), setting up FIXTURE for the
# analysis tests that read runs/NAME.
function(add_coupled_case_run name case label job_timeout fixture)
  math(EXPR ctest_timeout "${job_timeout} + 100")
  add_test(NAME coupled_${name}_run
    COMMAND $<TARGET_FILE:wavestrike> run ${PROJECT_SOURCE_DIR}/cases/${case}
            --out ${CMAKE_CURRENT_BINARY_DIR}/runs/${name} --timeout ${job_timeout})
  set_tests_properties(coupled_${name}_run PROPERTIES LABELS ${label} TIMEOUT ${ctest_timeout} RUN_SERIAL TRUE
    FIXTURES_SETUP ${fixture})
endfunction()
foreach(case float_square_half float_square_quarter float_rectangle rising_cylinder/dp_0.100 rising_cylinder/dp_0.050
             rising_cylinder/dp_0.025)
  if(case MATCHES "/")
    set(file ${PROJECT_SOURCE_DIR}/cases/${case}.yaml)
  else()
    set(file ${PROJECT_SOURCE_DIR}/cases/${case}/case.yaml)
  endif()
  string(REPLACE "/" "_" name ${case})
  add_test(NAME coupled_${name}
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_case_metrics.py $<TARGET_FILE:wavestrike> ${file}
            ${CMAKE_CURRENT_BINARY_DIR}/runs/${name})
  set_tests_properties(coupled_${name} PROPERTIES LABELS validation_long TIMEOUT 5400 RUN_SERIAL TRUE)
endforeach()

# The same cases with the structure as boundary particles in the fluid's sums (issue 11; each copy
# differs from its case only in `interface: boundary_particles`). The rising cylinder's copies miss the
# case's 2.2-2.7 m/s band from above (dp 0.1: 3.274 m/s, docs/notes/issue-11.md): expected failures.
# float_square_quarter's copy met both metrics in issue 11's session (64.09 deg); the half square's copy was
# not run: its outcome is unmeasured. The rectangle's copy (session 5) meets its tilt (90.29 deg) and angular
# velocity (0.0078 deg/s) but misses two checks: its FE energy balance is 0.024 against 0.01, and 43 fluid
# particles crossed the body (particles_through_structure, against 0). The expected failure is those two misses
# with the other two passing (the metrics print in this order), so a tilt miss or a crash still fails it.
foreach(case float_square_half/case_boundary_particles float_square_quarter/case_boundary_particles
             float_rectangle/case_boundary_particles rising_cylinder/dp_0.100_boundary_particles
             rising_cylinder/dp_0.050_boundary_particles rising_cylinder/dp_0.025_boundary_particles)
  string(REPLACE "/" "_" name ${case})
  add_test(NAME coupled_${name}
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_case_metrics.py $<TARGET_FILE:wavestrike>
            ${PROJECT_SOURCE_DIR}/cases/${case}.yaml ${CMAKE_CURRENT_BINARY_DIR}/runs/${name})
  set_tests_properties(coupled_${name} PROPERTIES LABELS validation_long TIMEOUT 5400 RUN_SERIAL TRUE)
  if(case MATCHES "rising_cylinder")
    # the expected miss itself (the peak above the band), not any failure: a crashed job prints no such line
    set_tests_properties(coupled_${name} PROPERTIES PASS_REGULAR_EXPRESSION "fe\\.peak_rise_velocity: [^\n]*FAIL")
  endif()
  if(case MATCHES "float_rectangle")
    set_tests_properties(coupled_${name} PROPERTIES PASS_REGULAR_EXPRESSION
      "fe\\.energy_balance_error: [^\n]*FAIL\nfe\\.final_angle_deg: [^\n]*pass\nfe\\.final_angular_velocity: [^\n]*pass\nsph\\.particles_through_structure: [^\n]*FAIL")
  endif()
endforeach()

# The rising cylinder's initial acceleration (mean over 0.1-0.3 s after release) against the potential-flow
# a0 = 2.116 m/s^2 of scripts/rising_cylinder_added_mass.py, within 5 % (issue 11), both interface models,
# on the runs of the tests above. Measured at dp 0.1: -43.6 % (contact potential), -24.6 % (boundary
# particles): known shortfalls, checked as such (--expect-miss: the test fails if a run is missing or if
# the start comes within 5 %).
foreach(case rising_cylinder/dp_0.100 rising_cylinder/dp_0.100_boundary_particles)
  string(REPLACE "/" "_" name ${case})
  add_test(NAME coupled_${name}_initial_acceleration
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/rising_cylinder_added_mass.py --check-initial 0.05 --expect-miss
            --history ${CMAKE_CURRENT_BINARY_DIR}/runs/${name}/fe/history.csv)
  set_tests_properties(coupled_${name}_initial_acceleration PROPERTIES LABELS validation_long TIMEOUT 600
    DEPENDS coupled_${name})
endforeach()

# The README's quickstart case (issue 10): the Antoci et al. (2007) rubber gate, about 30 s on 2 cores.
# Thresholds in scripts/check_elastic_gate.py (tip_ux_peak in 38-50 mm, RMS error <= 12 mm against the
# experiment's CSV, recomputed from fe/history.csv). It misses both by a few tenths of a millimetre
# (cases/elastic_gate_2d/README.md): an expected failure that checks the shortfall (--expect-miss), and
# fails when the targets are met or when the peak leaves 10 % of the published SPH-FEM result.
add_test(NAME coupled_elastic_gate_2d
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_elastic_gate.py $<TARGET_FILE:wavestrike>
          ${PROJECT_SOURCE_DIR}/cases/elastic_gate_2d/case.yaml ${CMAKE_CURRENT_BINARY_DIR}/runs/elastic_gate_2d
          --job-timeout 300 --expect-miss)
set_tests_properties(coupled_elastic_gate_2d PROPERTIES LABELS validation TIMEOUT 420 RUN_SERIAL TRUE)

# Issue 12: plate_hydrostatic_2d (Fourey et al. 2017), a 2 m water column on a clamped-clamped aluminium
# strip: the mean mid-span deflection over 0.25-0.5 s within 5 % of 7.06e-5 m (the static plate solution,
# plane strain, water and the strip's own weight: cases/plate_hydrostatic_2d/README.md), recomputed from
# fe/history.csv with the threshold given here, and no particle through the strip. dp = 0.04 m in the
# default suite (~40 s on the shared 2 cores), the case's dp = 0.02 m under validation_long (~2.5 min).
foreach(variant dp_0.04 case)
  if(variant STREQUAL "case")
    set(name plate_hydrostatic_2d)
    set(label validation_long)
  else()
    set(name plate_hydrostatic_2d_${variant})
    set(label validation)
  endif()
  add_test(NAME coupled_${name}
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_probe_mean.py $<TARGET_FILE:wavestrike>
            ${PROJECT_SOURCE_DIR}/cases/plate_hydrostatic_2d/${variant}.yaml ${CMAKE_CURRENT_BINARY_DIR}/runs/${name}
            --history fe/history.csv --column midspan_uy --window 0.25 0.5 --reference=-7.06e-5
            --relative-tolerance 0.05 --job-timeout 900)
  set_tests_properties(coupled_${name} PROPERTIES LABELS ${label} TIMEOUT 1200 RUN_SERIAL TRUE)
endforeach()

# Issue 12: wedge_constant_speed_2d, a rigid 20 deg wedge at a prescribed 2 m/s into calm water (~25 s on the
# shared 2 cores). One run (a fixture), then scripts/wedge_entry_analysis.py against FORMULAS.md 4a with the
# thresholds given here: the force coefficient F/(rho V^3 t) between von Karman and Wagner and above their
# midpoint (met: 44.2 against 23.7 and 58.5), and the wetted half-width within 10 % RMS of Wagner's, which is
# missed (19.4 %: the spray root's pressure peak is not resolved in the particles' pressure noise at dp = 0.01
# m; docs/notes/issue-12.md): an expected failure, matched on the analysis' own FAIL line.
set(wedge_dir ${CMAKE_CURRENT_BINARY_DIR}/runs/wedge_constant_speed_2d)
add_coupled_case_run(wedge_constant_speed_2d wedge_constant_speed_2d/case.yaml validation 600 wedge_constant_speed_2d)
add_test(NAME coupled_wedge_constant_speed_2d_force_coefficient
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/wedge_entry_analysis.py ${wedge_dir} --check-force)
add_test(NAME coupled_wedge_constant_speed_2d_half_width_error
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/wedge_entry_analysis.py ${wedge_dir}
          --max-half-width-error 0.10)
set_tests_properties(coupled_wedge_constant_speed_2d_force_coefficient coupled_wedge_constant_speed_2d_half_width_error
  PROPERTIES LABELS validation TIMEOUT 120 FIXTURES_REQUIRED wedge_constant_speed_2d)
# The expected failure must be the miss itself, not a crash of the analysis (WILL_FAIL would take either):
# the test passes while the script reports the half-width check as FAIL, and fails once it is met.
set_tests_properties(coupled_wedge_constant_speed_2d_half_width_error PROPERTIES
  PASS_REGULAR_EXPRESSION "half_width_error [0-9.]+ over [0-9]+ frames \\(tolerance 0.1\\): FAIL")

# Issue 11: the same wedge with boundary particles (case_boundary_particles.yaml, one key different; the
# analysis takes t = 0 at the nodes' surface, --interface boundary_particles). Measured (session 5): force
# coefficient 50.2 (met, 14 % below Wagner against the potential's 24 %); half-width 13.3 % RMS (missed, the
# potential's 19.4 %): an expected failure on the analysis' FAIL line, as above.
set(wedge_bp_dir ${CMAKE_CURRENT_BINARY_DIR}/runs/wedge_constant_speed_2d_boundary_particles)
add_coupled_case_run(wedge_constant_speed_2d_boundary_particles wedge_constant_speed_2d/case_boundary_particles.yaml
  validation 600 wedge_constant_speed_2d_boundary_particles)
add_test(NAME coupled_wedge_constant_speed_2d_boundary_particles_force_coefficient
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/wedge_entry_analysis.py ${wedge_bp_dir}
          --interface boundary_particles --check-force)
add_test(NAME coupled_wedge_constant_speed_2d_boundary_particles_half_width_error
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/wedge_entry_analysis.py ${wedge_bp_dir}
          --interface boundary_particles --max-half-width-error 0.10)
set_tests_properties(coupled_wedge_constant_speed_2d_boundary_particles_force_coefficient
  coupled_wedge_constant_speed_2d_boundary_particles_half_width_error
  PROPERTIES LABELS validation TIMEOUT 120 FIXTURES_REQUIRED wedge_constant_speed_2d_boundary_particles)
set_tests_properties(coupled_wedge_constant_speed_2d_boundary_particles_half_width_error PROPERTIES
  PASS_REGULAR_EXPRESSION "half_width_error [0-9.]+ over [0-9]+ frames \\(tolerance 0.1\\): FAIL")

# Issue 12: plate_hydrostatic_3d/relaxed.yaml, a 1 m water column on a clamped square aluminium shell plate
# after a 0.3 s coupled relaxation (~3-4 min on the shared 2 cores: validation_long). Centre deflection within
# 5 % of 0.00126 q a^4 / D = 2.635e-4 m (met: +2.3 %); the water's vertical force on the plate within 1 % of
# its weight 9810 N (missed: -2.9 %, cases/plate_hydrostatic_3d/README.md): checked as the known shortfall.
set(plate3d_dir ${CMAKE_CURRENT_BINARY_DIR}/runs/plate_hydrostatic_3d_relaxed)
add_test(NAME coupled_plate_hydrostatic_3d_centre_deflection
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_probe_mean.py $<TARGET_FILE:wavestrike>
          ${PROJECT_SOURCE_DIR}/cases/plate_hydrostatic_3d/relaxed.yaml ${plate3d_dir}
          --history fe/history.csv --column centre_uz --window 0.0 0.1 --reference=-2.635e-4
          --relative-tolerance 0.05 --job-timeout 1800)
set_tests_properties(coupled_plate_hydrostatic_3d_centre_deflection PROPERTIES LABELS validation_long TIMEOUT 2000
  RUN_SERIAL TRUE FIXTURES_SETUP plate_hydrostatic_3d)
add_test(NAME coupled_plate_hydrostatic_3d_contact_force
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_probe_mean.py $<TARGET_FILE:wavestrike>
          ${PROJECT_SOURCE_DIR}/cases/plate_hydrostatic_3d/relaxed.yaml ${plate3d_dir}
          --history sph/history.csv --column contact_force_z --window 0.0 0.1 --reference=-9810
          --relative-tolerance 0.01 --no-run --expect-miss)
set_tests_properties(coupled_plate_hydrostatic_3d_contact_force PROPERTIES LABELS validation_long TIMEOUT 60
  FIXTURES_REQUIRED plate_hydrostatic_3d)

# Issue 14: the Antoci et al. (2007) gate with the structure in CalculiX (wavestrike-ccx, a plane-strain
# slab of C3D8): the same targets as coupled_elastic_gate_2d (tip_ux_peak in 38-50 mm, RMS error <= 12 mm
# against the experiment's CSV beside the case), recomputed by the case's check.py from fe/interface.csv.
# About 18 min of wall on the loaded 2-core machine (100 000 ccx increments): validation_long.
if(TARGET wavestrike-ccx)
  set(gate_ccx_out ${CMAKE_CURRENT_BINARY_DIR}/runs/elastic_gate_ccx_2d)
  add_test(NAME coupled_elastic_gate_ccx_2d
    COMMAND sh -c "rm -rf '${gate_ccx_out}' && '$<TARGET_FILE:wavestrike>' run '${PROJECT_SOURCE_DIR}/cases/elastic_gate_ccx_2d/case.yaml' --out '${gate_ccx_out}' --timeout 5000 && /usr/bin/python3 '${PROJECT_SOURCE_DIR}/cases/elastic_gate_ccx_2d/check.py' '${gate_ccx_out}'")
  set_tests_properties(coupled_elastic_gate_ccx_2d PROPERTIES LABELS validation_long TIMEOUT 5400 RUN_SERIAL TRUE)
  # plate_hydrostatic_3d with the plate in CalculiX (10 x 10 S8R, expanded to C3D20R): centre deflection over
  # 0.2-0.4 s within 5 % of Timoshenko's -2.635e-4 m and the water's force within 1 % of its weight (check.py
  # holds the thresholds). 504 000 ccx increments, about 87 min projected on the loaded 2-core machine.
  # An expected failure on the centre deflection's own FAIL line (a crash or a missing output still fails; it
  # fails once the deflection is met). Measured (docs/notes/issue-14.md, Sessions 4 and 5; run stopped at
  # 0.137 s): mean centre deflection over 0.1-0.1375 s -7.75e-5 m, -71 % of the reference (-65 % of
  # wavestrike-fe's -2.235e-4 m over the same window), force -3 011 N; the water's force at t = 0.0025 s was a
  # tenth of its weight: the S8R's nodes every dp are too coarse for the contact, and ccx's expansion makes
  # the finer S8R 20 x 20 (nodes at dp/2) cost about 80 min of ccx alone (the C3D20R's through-thickness
  # increment, 7.93e-7 s, at 9-10 ms each). The window 0.2-0.4 s itself is not measured: the failure there is
  # projected from that start, not observed.
  set(plate_ccx_out ${CMAKE_CURRENT_BINARY_DIR}/runs/plate_hydrostatic_ccx_3d)
  add_test(NAME coupled_plate_hydrostatic_ccx_3d
    COMMAND sh -c "rm -rf '${plate_ccx_out}' && '$<TARGET_FILE:wavestrike>' run '${PROJECT_SOURCE_DIR}/cases/plate_hydrostatic_ccx_3d/case.yaml' --out '${plate_ccx_out}' --timeout 9000 && /usr/bin/python3 '${PROJECT_SOURCE_DIR}/cases/plate_hydrostatic_ccx_3d/check.py' '${plate_ccx_out}'")
  set_tests_properties(coupled_plate_hydrostatic_ccx_3d PROPERTIES LABELS validation_long TIMEOUT 9500 RUN_SERIAL TRUE
    PASS_REGULAR_EXPRESSION "centre_deflection: [^\n]*: FAIL")
  # float_square_half with the float in CalculiX (a *RIGID BODY: a C3D8R ring at dp/4 and a centre point mass;
  # wavestrike-ccx's coupled relaxation damps it and holds its ROT NODE): the final tilt 45 +- 2 deg and the
  # residual angular velocity below 1e-3 rad/s, as float_square_half (check.py holds the thresholds).
  # 760 000 windows (one ccx increment each): about 2-5 h on the loaded 2-core machine; a plain check: its
  # outcome at 40 s is not measured (docs/notes/issue-14.md, Session 5, has the tilt the partial run reached).
  set(float_ccx_out ${CMAKE_CURRENT_BINARY_DIR}/runs/float_square_half_ccx)
  add_test(NAME coupled_float_square_half_ccx
    COMMAND sh -c "rm -rf '${float_ccx_out}' && '$<TARGET_FILE:wavestrike>' run '${PROJECT_SOURCE_DIR}/cases/float_square_half_ccx/case.yaml' --out '${float_ccx_out}' --timeout 25000 && /usr/bin/python3 '${PROJECT_SOURCE_DIR}/cases/float_square_half_ccx/check.py' '${float_ccx_out}'")
  set_tests_properties(coupled_float_square_half_ccx PROPERTIES LABELS validation_long TIMEOUT 25500 RUN_SERIAL TRUE)
endif()

# Issue 13, moorings (docs/notes/issue-13-moorings.md). floating_box_waves_2d/moored_still.yaml: the box on two
# lines in still water after the coupled dynamic relaxation (~1 min: default suite, label validation); its
# fairlead pretension within 2 % of the elastic catenary (Irvine 1981; scripts/moored_body_analysis.py solves
# it for the fairlead where the run put the body).
set(box_moored_dir ${CMAKE_CURRENT_BINARY_DIR}/runs/floating_box_moored_still)
add_coupled_case_run(floating_box_moored_still floating_box_waves_2d/moored_still.yaml validation 600
  floating_box_moored_still)
add_test(NAME coupled_floating_box_moored_still_pretension
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/moored_body_analysis.py
          ${PROJECT_SOURCE_DIR}/cases/floating_box_waves_2d/moored_still.yaml ${box_moored_dir} --level-gauge level
          --window 0 0.5 --no-plot --require fairlead_tension_error:0.02 --require particles_through_structure:0)
set_tests_properties(coupled_floating_box_moored_still_pretension PROPERTIES LABELS validation TIMEOUT 120
  FIXTURES_REQUIRED floating_box_moored_still)

# floating_box_waves_2d/case.yaml: the free box in long waves (lambda/B = 21.5), heave RAO within 10 % of 1
# against the wave measured either side of it (validation_long).
set(box_waves_dir ${CMAKE_CURRENT_BINARY_DIR}/runs/floating_box_waves_2d)
add_coupled_case_run(floating_box_waves_2d floating_box_waves_2d/case.yaml validation_long 5000 floating_box_waves_2d)
add_test(NAME coupled_floating_box_waves_2d_heave_rao
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/moored_body_analysis.py
          ${PROJECT_SOURCE_DIR}/cases/floating_box_waves_2d/case.yaml ${box_waves_dir} --wave-gauges g_up,g_down
          --window 6 12 --no-plot --require heave_rao_error:0.10 --require particles_through_structure:0)
set_tests_properties(coupled_floating_box_waves_2d_heave_rao PROPERTIES LABELS validation_long TIMEOUT 120
  FIXTURES_REQUIRED floating_box_waves_2d)

# calm_buoy_2d: the 2D section of the paper's CALM buoy, 30 s coupled relaxation then 60 s of a 12 m wave.
# dp 1.5 m (about 4 min) and dp 0.75 m, both validation_long: relaxed draft within 1 % of
# Archimedes (with the lines' pull), fairlead tensions within 2 % of the catenary, no particle through the buoy.
foreach(variant case dp_0.75)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/runs/calm_buoy_2d_${variant})
  # dp 1.5 m takes about 4 min on the 2 cores: over the default suite's minute, so validation_long as well
  set(label validation_long)
  add_coupled_case_run(calm_buoy_2d_${variant} calm_buoy_2d/${variant}.yaml ${label} 5000 calm_buoy_2d_${variant})
  foreach(figure draft_error:0.01 fairlead_tension_error:0.02 particles_through_structure:0)
    string(REGEX REPLACE ":.*" "" fname ${figure})
    add_test(NAME coupled_calm_buoy_2d_${variant}_${fname}
      COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/moored_body_analysis.py
              ${PROJECT_SOURCE_DIR}/cases/calm_buoy_2d/${variant}.yaml ${dir} --level-gauge level --window 0 1
              --no-plot --require ${figure})
    set_tests_properties(coupled_calm_buoy_2d_${variant}_${fname} PROPERTIES LABELS ${label} TIMEOUT 120
      FIXTURES_REQUIRED calm_buoy_2d_${variant})
  endforeach()
endforeach()
# Measured at dp 1.5 m (docs/notes/issue-13-moorings.md): draft -9.5 % (3.184 m against 3.519 m): the buoy
# rides about 0.22 dp high on the contact layer, as the floats do (-1.3 % at a/20, issue 4), and at dp 1.5 m
# the draft is only 2.1 dp. An expected failure on the analysis' own FAIL line (a crash still fails); it
# passes once the draft is met. dp 0.75 m is not measured yet.
set_tests_properties(coupled_calm_buoy_2d_case_draft_error PROPERTIES
  PASS_REGULAR_EXPRESSION "check draft_error: [^\n]*: FAIL")
# dp 0.75 m, measured in session 4 (docs/notes/issue-13.md): draft -9.86 % (3.172 m against 3.519 m): no better
# than at 1.5 m, so the stand-off is not a fixed fraction of dp. The same expected failure. (That run stopped
# at t = 55 s: a spray particle left the 41 m domain; its fixture fails until the domain is raised.)
set_tests_properties(coupled_calm_buoy_2d_dp_0.75_draft_error PROPERTIES
  PASS_REGULAR_EXPRESSION "check draft_error: [^\n]*: FAIL")

# The same section with the buoy as boundary particles in the fluid's sums (issue 11): the copy differs from
# case.yaml only in `interface: boundary_particles`, an experiment on the draft's cause (the contact layer's
# stand-off). Same checks, validation_long.
set(dir ${CMAKE_CURRENT_BINARY_DIR}/runs/calm_buoy_2d_case_boundary_particles)
add_coupled_case_run(calm_buoy_2d_case_boundary_particles calm_buoy_2d/case_boundary_particles.yaml validation_long
  5000 calm_buoy_2d_case_boundary_particles)
foreach(figure draft_error:0.01 fairlead_tension_error:0.02 particles_through_structure:0)
  string(REGEX REPLACE ":.*" "" fname ${figure})
  add_test(NAME coupled_calm_buoy_2d_case_boundary_particles_${fname}
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/moored_body_analysis.py
            ${PROJECT_SOURCE_DIR}/cases/calm_buoy_2d/case_boundary_particles.yaml ${dir} --level-gauge level
            --window 0 1 --no-plot --require ${figure})
  set_tests_properties(coupled_calm_buoy_2d_case_boundary_particles_${fname} PROPERTIES LABELS validation_long
    TIMEOUT 120 FIXTURES_REQUIRED calm_buoy_2d_case_boundary_particles)
endforeach()
# Measured (docs/notes/issue-13.md, Session 4): draft -1.58 % (3.462 m against 3.517 m; the contact potential's
# -9.5 %), fairlead tensions -0.12 / +0.08 %, and 16 crossings in the wave (t = 13-16 s of the transient: fluid
# particles through the 4.5 m deep boundary-particle layers of the heaving, pitching buoy, in and out). Both
# misses are expected failures on the analysis' own FAIL line (a crash still fails).
foreach(fname draft_error particles_through_structure)
  set_tests_properties(coupled_calm_buoy_2d_case_boundary_particles_${fname} PROPERTIES
    PASS_REGULAR_EXPRESSION "check ${fname}: [^\n]*: FAIL")
endforeach()

# calm_buoy (3D, the paper's scene, dp 1.5 m): 30 s coupled relaxation then 60 s of the 12 m wave; about
# 2-3 hours on the loaded 2 cores (docs/notes/issue-13.md, Session 4): validation_long. The same references as
# the 2D section: relaxed draft within 1 % of Archimedes with the lines' pull, fairlead tensions within 2 % of
# the catenary, no particle through the buoy (scripts/moored_body_analysis_3d.py).
set(dir ${CMAKE_CURRENT_BINARY_DIR}/runs/calm_buoy)
add_coupled_case_run(calm_buoy calm_buoy/case.yaml validation_long 21600 calm_buoy)
foreach(figure draft_error:0.01 fairlead_tension_error:0.02 particles_through_structure:0)
  string(REGEX REPLACE ":.*" "" fname ${figure})
  add_test(NAME coupled_calm_buoy_${fname}
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/moored_body_analysis_3d.py
            ${PROJECT_SOURCE_DIR}/cases/calm_buoy/case.yaml ${dir} --level-gauge level --window 0 1 --no-plot
            --require ${figure})
  set_tests_properties(coupled_calm_buoy_${fname} PROPERTIES LABELS validation_long TIMEOUT 120
    FIXTURES_REQUIRED calm_buoy)
endforeach()
# Measured at dp 1.5 m (session 4, a 10 s relaxation): draft -11.7 % (3.237 m against 3.667 m), the contact
# layer's stand-off as in calm_buoy_2d: an expected failure on the analysis' FAIL line. Fairlead tensions met
# (-0.26 %); particles through the buoy not yet measured (that run had no 3D facets). Session 5 (relaxation_10s.yaml,
# the same scene with a 10 s relaxation, this branch's binaries): draft -11.676 %, tensions -0.33 %, and 0 particles
# through in the relaxation and the transient's first seconds; this test's own run (30 + 60 s) has not been run to its end.
set_tests_properties(coupled_calm_buoy_draft_error PROPERTIES PASS_REGULAR_EXPRESSION "check draft_error: [^\n]*: FAIL")

# Issue 12: the helicopter sub-floor drop (cases/subfloor_drop/dp_0.05.yaml, quarter model with SPH mirror planes,
# 600 kg at 7.95 m/s; ~2-5 min on the shared 2 cores: validation_long). One run (a fixture), then scripts/subfloor_analysis.py:
# no particle through the intact skin (met: 0), and the FE energy balance within 2 % (met: 2.3e-5 with the shells'
# strain in the mid-step geometry, time.shell_strain_geometry: midstep; with the rates at x^n it missed, 14 %:
# the elements' sigma:d_eps tally ran above the work of their forces; docs/notes/issue-12.md, Session 4).
set(subfloor_dir ${CMAKE_CURRENT_BINARY_DIR}/runs/subfloor_drop_dp0.05)
add_coupled_case_run(subfloor_drop_dp0.05 subfloor_drop/dp_0.05.yaml validation_long 1200 subfloor_drop_dp0.05)
add_test(NAME coupled_subfloor_drop_dp0.05_particles_through_structure
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/subfloor_analysis.py ${subfloor_dir}
          --only particles_through_structure)
add_test(NAME coupled_subfloor_drop_dp0.05_energy_balance
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/subfloor_analysis.py ${subfloor_dir}
          --only energy_balance_error --max-energy-error 0.02)
# Where the plastic strain is (the test article failed at the keel beam-frame joints and along the skin's
# attachment lines; scripts/subfloor_analysis.py --plastic-location, the lines found from the mesh): the largest
# strain on a joint or attachment-line shell (met at 5 and 4 cm: the keel-end frame-skin corner), and the mean on
# those shells above the mean elsewhere (missed at 5 cm: 0.89, the skin's free outer edge between frames yields
# as much; met at 4 cm: 1.17; docs/notes/issue-12.md, Session 5): the 5 cm miss an expected failure on its FAIL line.
add_test(NAME coupled_subfloor_drop_dp0.05_plastic_strain_at_joint
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/subfloor_analysis.py ${subfloor_dir} --plastic-location
          --only max_plastic_strain_on_line_or_joint)
add_test(NAME coupled_subfloor_drop_dp0.05_plastic_strain_lines_ratio
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/subfloor_analysis.py ${subfloor_dir} --plastic-location
          --only plastic_strain_lines_to_elsewhere)
set_tests_properties(coupled_subfloor_drop_dp0.05_particles_through_structure coupled_subfloor_drop_dp0.05_energy_balance
  coupled_subfloor_drop_dp0.05_plastic_strain_at_joint coupled_subfloor_drop_dp0.05_plastic_strain_lines_ratio
  PROPERTIES LABELS validation_long TIMEOUT 120 FIXTURES_REQUIRED subfloor_drop_dp0.05)
set_tests_properties(coupled_subfloor_drop_dp0.05_plastic_strain_lines_ratio PROPERTIES
  PASS_REGULAR_EXPRESSION "plastic_strain_lines_to_elsewhere [0-9.e+-]+ FAIL")
# The 4 cm and 3 cm drops (~2 and ~3.5 min on the shared 2 cores) and the paper's convergence check: their
# CFC 180 peaks within 10 % of each other (met: 129.2 g and 128.2 g, 0.8 %).
foreach(dp 0.04 0.03)
  add_coupled_case_run(subfloor_drop_dp${dp} subfloor_drop/dp_${dp}.yaml validation_long 2400 subfloor_drop_fine)
endforeach()
add_test(NAME coupled_subfloor_drop_peak_agreement_4cm_3cm
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/subfloor_analysis.py
          ${CMAKE_CURRENT_BINARY_DIR}/runs/subfloor_drop_dp0.04 --compare ${CMAKE_CURRENT_BINARY_DIR}/runs/subfloor_drop_dp0.03
          --only peak_difference_last_two --max-peak-difference 0.10)
# The 4 cm drop's energy balance (midstep shells, mirror planes: met, 1.4e-5) and plastic-strain location (met).
add_test(NAME coupled_subfloor_drop_dp0.04_energy_balance
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/subfloor_analysis.py ${CMAKE_CURRENT_BINARY_DIR}/runs/subfloor_drop_dp0.04
          --only energy_balance_error --max-energy-error 0.02)
add_test(NAME coupled_subfloor_drop_dp0.04_plastic_strain_lines_ratio
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/subfloor_analysis.py ${CMAKE_CURRENT_BINARY_DIR}/runs/subfloor_drop_dp0.04
          --plastic-location --only plastic_strain_lines_to_elsewhere)
set_tests_properties(coupled_subfloor_drop_peak_agreement_4cm_3cm coupled_subfloor_drop_dp0.04_energy_balance
  coupled_subfloor_drop_dp0.04_plastic_strain_lines_ratio PROPERTIES LABELS validation_long TIMEOUT 120
  FIXTURES_REQUIRED subfloor_drop_fine)

# Issue 12: wedge_elastic_10deg_2d, the Scolan hydroelastic aluminium wedge (10 deg, 30 m/s, 2D beams; ~1-2 min
# on the shared 2 cores). One run (a fixture), then scripts/wedge_elastic_analysis.py against the analytical
# curves copied into the case folder: the mid-panel deflection w_B within 15 % to 2.2 ms (wB_error) and the keel
# pressure's mean within 20 % (keel_pressure_mean_error). Session 4 missed both at dp 0.01 (wB_error 0.60: w_B follows the
# analytical curve to 1.5 ms, then overshoots to 17.8 mm against 11.1 mm at 2.2 ms; keel_pressure_mean_error
# 0.70: the keel node's force comes in spikes, mean 1.96 MPa against 6.50 MPa; docs/notes/issue-12.md, Session 4):
# expected failures matched on the script's own FAIL lines (a crash still fails).
set(wedge_el_dir ${CMAKE_CURRENT_BINARY_DIR}/runs/wedge_elastic_10deg_2d)
add_coupled_case_run(wedge_elastic_10deg_2d wedge_elastic_10deg_2d/case.yaml validation 900 wedge_elastic_10deg_2d)
add_test(NAME coupled_wedge_elastic_10deg_2d_wB_error
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/wedge_elastic_analysis.py ${wedge_el_dir}
          --only wB_error --max-wb-error 0.15)
add_test(NAME coupled_wedge_elastic_10deg_2d_keel_pressure_mean_error
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/wedge_elastic_analysis.py ${wedge_el_dir}
          --only keel_pressure_mean_error --max-keel-pressure-mean-error 0.20)
set_tests_properties(coupled_wedge_elastic_10deg_2d_wB_error coupled_wedge_elastic_10deg_2d_keel_pressure_mean_error
  PROPERTIES LABELS validation TIMEOUT 120 FIXTURES_REQUIRED wedge_elastic_10deg_2d)
# Session 5: the panel ends were not clamped (a rotation fixed beside a prescribed velocity was released,
# fe/src/model_builder.cpp); clamped, wB_error is 0.063 (met): a plain check now. The keel pressure still misses.
set_tests_properties(coupled_wedge_elastic_10deg_2d_keel_pressure_mean_error PROPERTIES
  PASS_REGULAR_EXPRESSION "keel_pressure_mean_error = [0-9.]+ \\(<= 0.2\\): FAIL")
