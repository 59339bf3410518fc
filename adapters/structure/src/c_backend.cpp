// The C interface (backend.h): a Backend that calls the C function table, and the case-file accessors.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/structure/backend.h"
#include "wavestrike/structure/backend.hpp"

namespace wavestrike::structure {

namespace {

struct Reason {
  char text[WS_REASON_SIZE] = {0};
  std::string str() const { return std::string(text, strnlen(text, WS_REASON_SIZE)); }
};

/// Throws the callback's reason when rc says it failed (bad input as a CaseError-like runtime_error).
void check_rc(int rc, const Reason& r, const char* what) {
  if (rc == WS_OK) return;
  std::string reason = r.str();
  if (reason.empty()) reason = std::string(what) + " failed (no reason given)";
  if (rc == WS_BAD_INPUT) throw std::invalid_argument(reason);
  throw Failure(reason);
}

class CBackend final : public Backend {
 public:
  CBackend(const ws_backend_ops& ops, const RunContext& ctx) : ops_(ops) {
    ws_run_context c{ctx.case_file.c_str(), ctx.out_dir.c_str(), ctx.restart.c_str(), ctx.rank, ctx.size, ctx.threads};
    Reason r;
    check_rc(ops_.create(&c, &state_, r.text), r, "create");
    int dim = 0;
    std::size_t count = 0;
    check_rc(ops_.interface_size(state_, &dim, &count, r.text), r, "interface_size");
    if (dim != 2 && dim != 3) throw std::runtime_error("interface_size: dimension " + std::to_string(dim));
    dim_ = dim;
    count_ = count;
  }
  ~CBackend() override {
    if (ops_.destroy) ops_.destroy(state_);
  }

  InterfaceNodes interface_nodes() override {
    InterfaceNodes n;
    n.dim = dim_;
    n.ids.resize(count_);
    n.positions.resize(count_ * dim_);
    n.areas.resize(count_);
    Reason r;
    check_rc(ops_.interface_nodes(state_, n.ids.data(), n.positions.data(), n.areas.data(), r.text), r,
             "interface_nodes");
    return n;
  }
  Phase read_restart(const std::string& file) override {
    Reason r;
    int phase = WS_TRANSIENT;
    check_rc(ops_.read_restart(state_, file.c_str(), &phase, r.text), r, "read_restart");
    return phase == WS_RELAXATION ? Phase::relaxation : Phase::transient;
  }
  void write_restart(const std::string& file) override {
    Reason r;
    check_rc(ops_.write_restart(state_, file.c_str(), r.text), r, "write_restart");
  }
  void set_relaxation(bool on) override {
    Reason r;
    check_rc(ops_.set_relaxation(state_, on ? 1 : 0, r.text), r, "set_relaxation");
  }
  double stable_time_step() override {
    Reason r;
    double dt = 0;
    check_rc(ops_.stable_time_step(state_, &dt, r.text), r, "stable_time_step");
    return dt;
  }
  void interface_state(std::vector<double>& x, std::vector<double>& v) override {
    x.resize(count_ * dim_);
    v.resize(count_ * dim_);
    Reason r;
    check_rc(ops_.interface_state(state_, x.data(), v.data(), r.text), r, "interface_state");
  }
  void advance(const Window& w, std::span<const double> forces) override {
    if (forces.size() != count_ * dim_)
      throw std::runtime_error("advance: " + std::to_string(forces.size()) + " force values for " +
                               std::to_string(count_) + " nodes");
    Reason r;
    check_rc(ops_.advance(state_, &c_window(w), forces.data(), r.text), r, "advance");
  }
  std::int64_t time_ticks() const override { return ops_.time_ticks(state_); }
  Energies energies() const override {
    Energies e;
    if (ops_.energies) ops_.energies(state_, &e.kinetic, &e.internal, &e.external_work, &e.interface_work);
    return e;
  }
  void output(const Window& w) override {
    if (!ops_.output) return;
    Reason r;
    check_rc(ops_.output(state_, &c_window(w), r.text), r, "output");
  }
  nlohmann::json summary() override {
    if (!ops_.summary) return nlohmann::json::object();
    std::vector<char> text(1 << 20, '\0');
    Reason r;
    check_rc(ops_.summary(state_, text.data(), text.size(), r.text), r, "summary");
    text.back() = '\0';
    try {
      return nlohmann::json::parse(text.data());
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("summary: not a JSON object: ") + e.what());
    }
  }

 private:
  const ws_window& c_window(const Window& w) {
    ends_.resize(static_cast<std::size_t>(w.n_sub) + 1);
    for (int k = 0; k <= w.n_sub; ++k) ends_[k] = k == 0 ? w.t_ticks : w.sub_step_end_ticks(k);
    cw_ = ws_window{w.index,
                    w.phase == Phase::relaxation ? WS_RELAXATION : WS_TRANSIENT,
                    w.t_ticks,
                    w.dt_ticks,
                    w.n_sub,
                    ends_.data(),
                    w.write_output,
                    w.write_restart,
                    w.ends_phase,
                    w.ends_run};
    return cw_;
  }

  ws_backend_ops ops_;
  void* state_ = nullptr;
  int dim_ = 3;
  std::size_t count_ = 0;
  std::vector<std::int64_t> ends_;
  ws_window cw_{};
};

/// The mapping at the dotted `section` of the case.
common::CaseNode section_of(const char* case_file, const char* section) {
  common::CaseNode n = common::CaseNode::load_file(case_file);
  std::stringstream ss(section ? section : "");
  std::string part;
  while (std::getline(ss, part, '.'))
    if (!part.empty()) n = n.map(part);
  return n;
}

template <class F>
int guarded(char* reason, F&& f) {
  try {
    f();
    return WS_OK;
  } catch (const std::exception& e) {
    if (reason) {
      std::strncpy(reason, e.what(), WS_REASON_SIZE - 1);
      reason[WS_REASON_SIZE - 1] = '\0';
    }
    return WS_BAD_INPUT;
  }
}

}  // namespace

}  // namespace wavestrike::structure

using namespace wavestrike;

extern "C" int ws_run_backend(int argc, char** argv, const char* program_name, const ws_backend_ops* ops) {
  structure::BackendProgram program;
  program.name = program_name ? program_name : "a C back end";
  if (!ops || !ops->check || !ops->create || !ops->interface_size || !ops->interface_nodes || !ops->read_restart ||
      !ops->write_restart || !ops->set_relaxation || !ops->stable_time_step || !ops->interface_state || !ops->advance ||
      !ops->time_ticks) {
    std::fprintf(stderr, "[%s] error: ws_run_backend: a required function of ws_backend_ops is NULL\n",
                 program.name.c_str());
    return common::kExitBadInput;
  }
  const ws_backend_ops table = *ops;
  program.check = [table](const std::string& case_file) {
    structure::Reason r;
    structure::check_rc(table.check(case_file.c_str(), r.text), r, "check");
    return r.str();
  };
  program.make = [table](const structure::RunContext& ctx) -> std::unique_ptr<structure::Backend> {
    return std::make_unique<structure::CBackend>(table, ctx);
  };
  return structure::run_backend(argc, argv, program);
}

extern "C" int ws_case_allow_keys(const char* case_file, const char* section, const char* const* keys,
                                  size_t n_keys, char* reason) {
  return structure::guarded(reason, [&] {
    std::vector<std::string> allowed(keys, keys + n_keys);
    structure::section_of(case_file, section).allow_keys(allowed);
  });
}

extern "C" int ws_case_real(const char* case_file, const char* section, const char* key, double lo, double hi,
                            int required, double* value, char* reason) {
  return structure::guarded(reason, [&] {
    const auto s = structure::section_of(case_file, section);
    if (required || s.has(key)) *value = s.real(key, common::Bounds::closed(lo, hi));
  });
}

extern "C" int ws_case_reals(const char* case_file, const char* section, const char* key, size_t n, int required,
                             double* values, char* reason) {
  return structure::guarded(reason, [&] {
    const auto s = structure::section_of(case_file, section);
    if (!required && !s.has(key)) return;
    const auto v = s.reals(key, n);
    std::copy(v.begin(), v.end(), values);
  });
}

extern "C" int ws_case_integer(const char* case_file, const char* section, const char* key, long long lo,
                               long long hi, int required, long long* value, char* reason) {
  return structure::guarded(reason, [&] {
    const auto s = structure::section_of(case_file, section);
    if (required || s.has(key))
      *value = s.integer(key, common::Bounds::closed(static_cast<double>(lo), static_cast<double>(hi)));
  });
}

extern "C" int ws_make_dir(const char* path, char* reason) {
  const int rc = structure::guarded(reason, [&] { std::filesystem::create_directories(path); });
  return rc == WS_OK ? WS_OK : WS_FAILED;
}
