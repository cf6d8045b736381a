#include "sundials_integrator.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace fl {

struct SundialsIntegrator::Impl {
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;
  OdeSystem* sys = nullptr;
  std::size_t n = 0, nev = 0;
  std::vector<int> dirs, rootsfound;
  std::string last_error;
  void free_solver() {
    if (NLS) { SUNNonlinSolFree(NLS); NLS = nullptr; }
    if (LS) { SUNLinSolFree(LS); LS = nullptr; }
    if (A) { SUNMatDestroy(A); A = nullptr; }
    if (y) { N_VDestroy(y); y = nullptr; }
  }
};

namespace {
using Impl = SundialsIntegrator::Impl;

int rhs_cb(realtype t, N_Vector y, N_Vector ydot, void* ud) {
  auto* im = static_cast<Impl*>(ud);
  double* f = N_VGetArrayPointer(ydot);
  im->sys->rhs(t, N_VGetArrayPointer(y), f);
  for (std::size_t k = 0; k < im->n; ++k)
    if (!std::isfinite(f[k])) return 1;  // recoverable: the solver retries with a smaller step
  return 0;
}

int root_cb(realtype t, N_Vector y, realtype* g, void* ud) {
  auto* im = static_cast<Impl*>(ud);
  im->sys->events(t, N_VGetArrayPointer(y), g);
  return 0;
}

void cv_err(int code, const char* module, const char* function, char* msg, void* ud) {
  auto* im = static_cast<Impl*>(ud);
  im->last_error = std::string(module) + "/" + function + " (" + std::to_string(code) + "): " + msg;
}
void ark_err(int code, const char* module, const char* function, char* msg, void* ud) {
  cv_err(code, module, function, msg, ud);
}

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("SUNDIALS: ") + what + " failed (" + std::to_string(flag) + ")");
}
}  // namespace

SundialsIntegrator::SundialsIntegrator(Kind kind, const IntegratorOptions& opt)
    : kind_(kind), opt_(opt), impl_(std::make_unique<Impl>()) {
  if (!(opt.rtol > 0) || !(opt.atol > 0))
    throw std::invalid_argument("adaptive integrator: --rtol and --atol must be > 0");
  check(SUNContext_Create(nullptr, &impl_->ctx), "SUNContext_Create");
}

SundialsIntegrator::~SundialsIntegrator() {
  if (impl_->mem) {
    if (kind_ == Kind::ArkodeErk) ERKStepFree(&impl_->mem);
    else CVodeFree(&impl_->mem);
  }
  impl_->free_solver();
  SUNContext_Free(&impl_->ctx);
}

std::string SundialsIntegrator::name() const {
  switch (kind_) {
    case Kind::CvodeAdams: return "cvode-adams";
    case Kind::CvodeBdf: return "cvode-bdf";
    default: return "arkode-erk";
  }
}

void SundialsIntegrator::harvest_stats() {
  if (!impl_->mem) return;
  long ns = 0, nf = 0, nfl = 0, ne = 0, nc = 0, ng = 0;
  if (kind_ == Kind::ArkodeErk) {
    ERKStepGetNumSteps(impl_->mem, &ns);
    ERKStepGetNumRhsEvals(impl_->mem, &nf);
    ERKStepGetNumErrTestFails(impl_->mem, &ne);
    if (impl_->nev) ERKStepGetNumGEvals(impl_->mem, &ng);
  } else {
    CVodeGetNumSteps(impl_->mem, &ns);
    CVodeGetNumRhsEvals(impl_->mem, &nf);
    if (kind_ == Kind::CvodeBdf) CVodeGetNumLinRhsEvals(impl_->mem, &nfl);
    CVodeGetNumErrTestFails(impl_->mem, &ne);
    CVodeGetNumNonlinSolvConvFails(impl_->mem, &nc);
    if (impl_->nev) CVodeGetNumGEvals(impl_->mem, &ng);
  }
  stats_.steps = base_.steps + ns;
  stats_.rhs_evals = base_.rhs_evals + nf + nfl;
  stats_.error_test_failures = base_.error_test_failures + ne;
  stats_.nonlinear_failures = base_.nonlinear_failures + nc;
  stats_.event_evals = base_.event_evals + ng;
}

void SundialsIntegrator::reset(OdeSystem& sys, double t0, const double* y0) {
  Impl& im = *impl_;
  const std::size_t n = sys.size();
  if (im.mem && (n != im.n)) {  // size change: start from scratch
    harvest_stats(); base_ = stats_;
    if (kind_ == Kind::ArkodeErk) ERKStepFree(&im.mem); else CVodeFree(&im.mem);
    im.mem = nullptr;
    im.free_solver();
  }
  im.sys = &sys;
  if (!im.mem) {
    im.n = n;
    im.y = N_VNew_Serial(static_cast<sunindextype>(n), im.ctx);
    std::copy(y0, y0 + n, N_VGetArrayPointer(im.y));
    if (kind_ == Kind::ArkodeErk) {
      im.mem = ERKStepCreate(rhs_cb, t0, im.y, im.ctx);
      if (!im.mem) throw std::runtime_error("SUNDIALS: ERKStepCreate failed");
      check(ERKStepSetUserData(im.mem, &im), "ERKStepSetUserData");
      check(ERKStepSetErrHandlerFn(im.mem, ark_err, &im), "ERKStepSetErrHandlerFn");
      check(ERKStepSStolerances(im.mem, opt_.rtol, opt_.atol), "ERKStepSStolerances");
      check(ERKStepSetMaxNumSteps(im.mem, opt_.max_internal_steps), "ERKStepSetMaxNumSteps");
      if (opt_.max_step > 0) check(ERKStepSetMaxStep(im.mem, opt_.max_step), "ERKStepSetMaxStep");
      ERKStepSetNoInactiveRootWarn(im.mem);
    } else {
      im.mem = CVodeCreate(kind_ == Kind::CvodeAdams ? CV_ADAMS : CV_BDF, im.ctx);
      if (!im.mem) throw std::runtime_error("SUNDIALS: CVodeCreate failed");
      check(CVodeInit(im.mem, rhs_cb, t0, im.y), "CVodeInit");
      check(CVodeSetUserData(im.mem, &im), "CVodeSetUserData");
      check(CVodeSetErrHandlerFn(im.mem, cv_err, &im), "CVodeSetErrHandlerFn");
      check(CVodeSStolerances(im.mem, opt_.rtol, opt_.atol), "CVodeSStolerances");
      check(CVodeSetMaxNumSteps(im.mem, opt_.max_internal_steps), "CVodeSetMaxNumSteps");
      if (opt_.max_step > 0) check(CVodeSetMaxStep(im.mem, opt_.max_step), "CVodeSetMaxStep");
      CVodeSetNoInactiveRootWarn(im.mem);
      if (kind_ == Kind::CvodeBdf) {
        im.A = SUNDenseMatrix(static_cast<sunindextype>(n), static_cast<sunindextype>(n), im.ctx);
        im.LS = SUNLinSol_Dense(im.y, im.A, im.ctx);
        check(CVodeSetLinearSolver(im.mem, im.LS, im.A), "CVodeSetLinearSolver");
      } else {
        im.NLS = SUNNonlinSol_FixedPoint(im.y, 0, im.ctx);
        check(CVodeSetNonlinearSolver(im.mem, im.NLS), "CVodeSetNonlinearSolver");
      }
    }
  } else {
    ++stats_.restarts;
    harvest_stats(); base_ = stats_;
    std::copy(y0, y0 + n, N_VGetArrayPointer(im.y));
    if (kind_ == Kind::ArkodeErk) check(ERKStepReInit(im.mem, rhs_cb, t0, im.y), "ERKStepReInit");
    else check(CVodeReInit(im.mem, t0, im.y), "CVodeReInit");
  }
  base_.restarts = stats_.restarts;
  t_internal_ = t0;
  pending_root_ = false;
  // Root functions (their number may change with the system's mode).
  im.nev = sys.num_events();
  im.dirs.resize(im.nev);
  im.rootsfound.resize(im.nev);
  for (std::size_t i = 0; i < im.nev; ++i) im.dirs[i] = sys.event_direction(i);
  const int nr = static_cast<int>(im.nev);
  if (kind_ == Kind::ArkodeErk) {
    check(ERKStepRootInit(im.mem, nr, nr ? root_cb : nullptr), "ERKStepRootInit");
    if (nr) check(ERKStepSetRootDirection(im.mem, im.dirs.data()), "ERKStepSetRootDirection");
  } else {
    check(CVodeRootInit(im.mem, nr, nr ? root_cb : nullptr), "CVodeRootInit");
    if (nr) check(CVodeSetRootDirection(im.mem, im.dirs.data()), "CVodeSetRootDirection");
  }
}

AdvanceStatus SundialsIntegrator::advance(double t_out, double& t, double* y) {
  Impl& im = *impl_;
  fired_.clear();
  const bool ark = kind_ == Kind::ArkodeErk;
  auto interpolate = [&](double tq) {
    int f = ark ? ERKStepGetDky(im.mem, tq, 0, im.y) : CVodeGetDky(im.mem, tq, 0, im.y);
    if (f < 0) throw std::runtime_error("SUNDIALS: dense output at t = " + std::to_string(tq) + " failed");
    t = tq;
    std::copy(N_VGetArrayPointer(im.y), N_VGetArrayPointer(im.y) + im.n, y);
    return AdvanceStatus::ReachedTime;
  };
  if (pending_root_) {
    if (t_root_ <= t_out) {
      pending_root_ = false;
      t = t_root_;
      std::copy(y_root_.begin(), y_root_.end(), y);
      fired_ = fired_root_;
      return AdvanceStatus::Event;
    }
    return interpolate(t_out);
  }
  if (t_internal_ >= t_out) return interpolate(t_out);
  if (t_out - t_internal_ <= 8 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t_out))) {
    // closer than the solver can step (an event right before an output time): the state is unchanged
    t = t_out;
    std::copy(N_VGetArrayPointer(im.y), N_VGetArrayPointer(im.y) + im.n, y);
    return AdvanceStatus::ReachedTime;
  }
  const double tstop = (std::isfinite(horizon_) && horizon_ > t_out) ? horizon_ : t_out;
  for (;;) {
    realtype tret = t_internal_;
    int flag = ark ? ERKStepEvolve(im.mem, tstop, im.y, &tret, ARK_ONE_STEP)
                   : CVode(im.mem, tstop, im.y, &tret, CV_ONE_STEP);
    harvest_stats();
    if (flag < 0) {
      error_ = im.last_error.empty() ? "SUNDIALS failure " + std::to_string(flag) : im.last_error;
      t = t_internal_;
      std::copy(N_VGetArrayPointer(im.y), N_VGetArrayPointer(im.y) + im.n, y);
      return AdvanceStatus::Failure;
    }
    if (flag == CV_ROOT_RETURN) {  // == ARK_ROOT_RETURN == 2
      if (ark) ERKStepGetRootInfo(im.mem, im.rootsfound.data());
      else CVodeGetRootInfo(im.mem, im.rootsfound.data());
      std::vector<int> fired;
      for (std::size_t i = 0; i < im.nev; ++i)
        if (im.rootsfound[i] != 0) fired.push_back(static_cast<int>(i));
      if (tret <= t_out) {
        t = tret;
        std::copy(N_VGetArrayPointer(im.y), N_VGetArrayPointer(im.y) + im.n, y);
        fired_ = std::move(fired);
        return AdvanceStatus::Event;
      }
      pending_root_ = true;
      t_root_ = tret;
      y_root_.assign(N_VGetArrayPointer(im.y), N_VGetArrayPointer(im.y) + im.n);
      fired_root_ = std::move(fired);
      return interpolate(t_out);
    }
    ark ? ERKStepGetCurrentTime(im.mem, &t_internal_) : CVodeGetCurrentTime(im.mem, &t_internal_);
    if (t_internal_ >= t_out) return interpolate(t_out);
  }
}

}  // namespace fl
