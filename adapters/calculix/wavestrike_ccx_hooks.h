/* The coupling hooks that the project's patch (nonlingeo.patch) puts into CalculiX 2.20's nonlinear
   dynamic loop (nonlingeo.c); implemented by wavestrike-ccx (ccx_backend.cpp), which runs ccx's main on
   a thread of its own and hands control between it and the structure back-end runner at each hook.
   ITG is CalculiX's integer (int without -DINTSIZE64, the Debian build). Arrays are CalculiX's own:
   node n (1-based) has co[3(n-1)+j]; vold/veold/accold[mt(n-1)+1+j] with mt = mi[1]+1 (slot 0: temperature). */
#ifndef WAVESTRIKE_CCX_HOOKS_H
#define WAVESTRIKE_CCX_HOOKS_H
#ifdef __cplusplus
extern "C" {
#endif

/* Just before wavestrike_ccx_setup: the deck's MPCs (ipompc: each MPC's first term, 1-based into nodempc's
   triples node, dof, next; labmpc 20 characters each). A *RIGID BODY is one 'RIGID' MPC per node and
   direction, terms (node, dof), (ref node, dof), (rot node, 1..3), ... (rigidmpc.f): the back end keeps the
   node -> ref node pairs of the bodies whose rot node it holds during a relaxation. */
void wavestrike_ccx_mpcs(ITG *nmpc, ITG *ipompc, ITG *nodempc, char *labmpc);
/* Before the step's initial acceleration (and the first mass matrix): finds the interface node set,
   maps it onto the deck's *CLOAD entries, publishes the interface and the stable increment *tinc (ccx's
   Courant estimate in explicit dynamics), then waits for the first window and writes its forces into
   xforcact. A restart read by the runner sets vold, veold, accold, sti, xstate and *theta here. */
void wavestrike_ccx_setup(double *co, ITG *nk, ITG *kon, ITG *ipkon, char *lakon, ITG *ne, char *set,
                          ITG *nset, ITG *istartset, ITG *iendset, ITG *ialset, ITG *nodeforc, ITG *ndirforc,
                          ITG *nforc, double *xforcact, double *vold, double *veold, double *accold, ITG *mi,
                          double *tinc, double *tper, double *theta, ITG *iexpl, double *sti, double *xstate,
                          ITG *nstate_);
/* Start of an increment (each attempt): bounds dtheta by the next sub-step end of the window (explicit:
   sets it to exactly that end). icutb > 0: ccx repeats a cut-back increment (implicit only). */
void wavestrike_ccx_increment_start(double *theta, double *dtheta, double *tper, ITG *icutb, ITG *iexpl);
/* After the loads of the increment's end are evaluated (tempload): the held interface forces. */
void wavestrike_ccx_forces(double *xforcact);
/* After the external loads of an increment are assembled (fext, by equation; nactdof maps node and
   direction to an equation): the held interface forces on the expanded nodes of interface shell nodes,
   which carry no *CLOAD (see ccx_backend.cpp). */
void wavestrike_ccx_fext(double *fext, ITG *nactdof, ITG *mi);
/* After the first mass matrix (mafillsm): adb, by equation, is explicit dynamics' lumped mass when
   *iexpl > 1; the back end copies it per node and direction (nactdof) for the kinetic energy. */
void wavestrike_ccx_mass(double *adb, ITG *nactdof, ITG *mi, ITG *iexpl);
/* End of a converged increment: records the state (energy: ccx's internal, kinetic, contact and friction
   energies, allwk its external work, both computed when *nener == 1); at the window's end hands control to
   the runner and waits for the next window. */
void wavestrike_ccx_increment_end(double *theta, double *vold, double *veold, double *accold, double *sti,
                                  double *xstate, double *energy, double *allwk, ITG *nener);
/* After the increment loop: the step (its *DYNAMIC period) is over. */
void wavestrike_ccx_step_end(double *theta);

#ifdef __cplusplus
}
#endif
#endif
