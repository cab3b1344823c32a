// balsim — ARKODE ERKStep as a Stepper of the event driver (event_driver.hpp):
//  * ERKStepEvolve in ARK_ONE_STEP mode towards the segment end, which is its stop time
//    (ERKStepSetStopTime); at every discontinuity and after every state jump the driver
//    re-initialises it with ERKStepReset (a one-step method loses nothing but its step-size
//    history there).
//  * State events are ARKODE's root functions (directions via ERKStepSetRootDirection),
//    samples and located states come from ERKStepGetDky (ARKODE's Hermite interpolant of
//    the last step).
//  * A failed step: the state is ARKODE's last completed step if it took one since the
//    last reset, else the driver's last good state; the message names the state components
//    with the largest weighted local errors (ERKStepGetEstLocalErrors × ERKStepGetErrWeights).
#include "balsim/integrators/erk_integrator.hpp"

#include <algorithm>
#include <memory>
#include <optional>
#include <utility>

#include "event_driver.hpp"
#include "steppers.hpp"
#include "fast_nvector.hpp"
#include "integration_common.hpp"
#include "sundials_callbacks.hpp"
#include "sundials_handles.hpp"

namespace balsim {
namespace {

/// ErkSettings::table names → ARKODE's table IDs (every ERK table SUNDIALS 6.4.1 ships).
const std::vector<std::pair<std::string, ARKODE_ERKTableID>>& erk_tables() {
  static const std::vector<std::pair<std::string, ARKODE_ERKTableID>> t = {
      {"heun-euler-2-1-2", ARKODE_HEUN_EULER_2_1_2},
      {"bogacki-shampine-4-2-3", ARKODE_BOGACKI_SHAMPINE_4_2_3},
      {"ark324l2sa-erk-4-2-3", ARKODE_ARK324L2SA_ERK_4_2_3},
      {"zonneveld-5-3-4", ARKODE_ZONNEVELD_5_3_4},
      {"ark436l2sa-erk-6-3-4", ARKODE_ARK436L2SA_ERK_6_3_4},
      {"sayfy-aburub-6-3-4", ARKODE_SAYFY_ABURUB_6_3_4},
      {"cash-karp-6-4-5", ARKODE_CASH_KARP_6_4_5},
      {"fehlberg-6-4-5", ARKODE_FEHLBERG_6_4_5},
      {"dormand-prince-7-4-5", ARKODE_DORMAND_PRINCE_7_4_5},
      {"ark548l2sa-erk-8-4-5", ARKODE_ARK548L2SA_ERK_8_4_5},
      {"verner-8-5-6", ARKODE_VERNER_8_5_6},
      {"fehlberg-13-7-8", ARKODE_FEHLBERG_13_7_8},
      {"knoth-wolke-3-3", ARKODE_KNOTH_WOLKE_3_3},
      {"ark437l2sa-erk-7-3-4", ARKODE_ARK437L2SA_ERK_7_3_4},
      {"ark548l2sab-erk-8-4-5", ARKODE_ARK548L2SAb_ERK_8_4_5}};
  return t;
}

ARKODE_ERKTableID table_id(const std::string& name) {
  for (const auto& [n, id] : erk_tables())
    if (n == name) return id;
  return ARKODE_ERK_NONE;
}

/// SUNDIALS 6.4.1's ERKStep takes f at a table's last stage for f(t + h, y_new) — the next
/// step's first stage and the Hermite interpolant's end slope — whenever that stage has c = 1,
/// also when its row of A is not b, where the stage state is not y_new. Measured on
/// y'' = −y with a fixed step (docs/integrators.md, "Verner 6(5)"): s − 1 rhs per step and
/// Verner 6(5)'s step 2 exactly that of a first stage f(Y_s); nine of the fifteen tables
/// (Heun–Euler, Sayfy–Aburub, Verner 6(5), Fehlberg 7(8) and the five ARK ERKs) have c_s = 1
/// without being FSAL. Such a table goes to ARKODE with one stage appended: c = 1, its row of A = b, weight
/// 0 — its state is y_new (up to the order of the sums), so ARKODE's reuse is right and a step
/// costs the method's s rhs. Null for the tables ARKODE steps as they are.
struct TableFree {
  void operator()(ARKodeButcherTable b) const noexcept { ARKodeButcherTable_Free(b); }
};
using TableOwner = std::unique_ptr<ARKodeButcherTableMem, TableFree>;

TableOwner fsal_safe_table(ARKODE_ERKTableID id) {
  const TableOwner B(ARKodeButcherTable_LoadERK(id));
  if (!B) return nullptr;
  const int s = B->stages;
  bool fsal = true;
  for (int j = 0; j < s; ++j) fsal = fsal && B->A[s - 1][j] == B->b[j];
  if (B->c[s - 1] != 1.0 || fsal) return nullptr;
  const int n = s + 1;
  std::vector<sunrealtype> A(static_cast<std::size_t>(n * n), 0.0), c(n, 0.0), b(n, 0.0), d(n, 0.0);
  for (int i = 0; i < s; ++i) {
    c[i] = B->c[i];
    b[i] = B->b[i];
    d[i] = B->d != nullptr ? B->d[i] : 0.0;
    for (int j = 0; j < s; ++j) A[static_cast<std::size_t>(i * n + j)] = B->A[i][j];
  }
  c[s] = 1.0;
  for (int j = 0; j < s; ++j) A[static_cast<std::size_t>(s * n + j)] = B->b[j];
  return TableOwner(ARKodeButcherTable_Create(n, B->q, B->p, c.data(), A.data(), b.data(),
                                              B->d != nullptr ? d.data() : nullptr));
}

}  // namespace

const std::vector<std::string>& erk_table_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& e : erk_tables()) v.push_back(e.first);
    return v;
  }();
  return names;
}

void validate_erk_settings(const ErkSettings& s) {
  if (!(s.rtol > 0.0)) throw InputError("erk.rtol", "must be > 0");
  if (!(s.atol >= 0.0)) throw InputError("erk.atol", "must be >= 0");
  if (s.max_steps <= 0) throw InputError("erk.max_steps", "must be > 0");
  if (!(s.h_init >= 0.0)) throw InputError("erk.h_init", "must be >= 0 (0 = automatic)");
  if (!(s.h_max >= 0.0)) throw InputError("erk.h_max", "must be >= 0 (0 = unlimited)");
  if (s.adaptivity < -1 || s.adaptivity > 5) throw InputError("erk.adaptivity", "must be -1 (default) or 0 … 5");
  if (!(s.safety >= 0.0 && s.safety < 1.0)) throw InputError("erk.safety", "must be in (0, 1) (0 = default)");
  if (!(s.error_bias == 0.0 || s.error_bias >= 1.0)) throw InputError("erk.error_bias", "must be >= 1 (0 = default)");
  if (!(s.max_growth == 0.0 || s.max_growth > 1.0)) throw InputError("erk.max_growth", "must be > 1 (0 = default)");
  if (!(s.max_efail_growth >= 0.0 && s.max_efail_growth <= 1.0))
    throw InputError("erk.max_efail_growth", "must be in (0, 1] (0 = default)");
  if (table_id(s.table) == ARKODE_ERK_NONE) {
    std::string all;
    for (const auto& n : erk_table_names()) all += (all.empty() ? "" : ", ") + n;
    throw InputError("erk.table", "'" + s.table + "' is not an ERK table of SUNDIALS 6.4 (" + all + ")");
  }
  detail::validate_atol_groups(s.atol_groups, "erk");
}

namespace detail {
namespace {

/// Owns every ARKODE object of one run; members are destroyed in reverse order.
class ErkStepper final : public Stepper {
 public:
  explicit ErkStepper(const ErkSettings& s) : s_(s) {}
  const char* name() const override { return "erk"; }
  /// The first run creates every ARKODE object; a later run of the same size and event count
  /// (IntegratorSession: one stepper per thread) re-initialises them (ERKStepReInit) instead.
  void start(double t0, ConstVec y0) override {
    // The step end's rhs serves the root functions there (SharedEvaluation): the problem puts
    // this run's in shared_ (re-pointing the one a kept stepper already holds).
    SharedEvaluation* shared = nullptr;
    if (s_.share_step_end && problem_->shared_evaluation) {
      problem_->shared_evaluation(shared_);
      shared = shared_.get();
      if (shared) validate_shared_evaluation(*problem_, *shared, check_);
    }
    cb_.attach(*problem_, *branch_, *guard_, shared);
    cb_.error = nullptr;
    cb_.message.clear();
    t_ = t0;
    steps_since_reset_ = 0;
    const auto& ev = problem_->state_events;
    const auto ck = [&](int flag, const char* call) { check(flag, call, t0, cb_.message, FlagFamily::Arkode); };
    if (mem_ && n_ == y0.size() && n_roots_ == ev.size()) {
      // A new run on the same memory: ERKStepReInit, which resets what a fresh ERKStepCreate
      // starts from (counters, step-size history, first-step estimate) and creates nothing —
      // ERKStepReset keeps the step-size history and so is not bit-identical to a fresh run.
      // Measured: the same steps and states; ARKODE evaluates f 2–3 more times at the start
      // (tests/test_integrator_session.cpp).
      std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y_.get()));
      ck(ERKStepReInit(mem_.get(), sundials_rhs, t0, y_.get()), "ERKStepReInit");
      base_ = {};  // ERKStepReInit zeroes the counters
    } else {
      create(t0, y0);
    }
    void* m = mem_.get();
    absolute_tolerance(*problem_, s_.atol, s_.atol_groups, atol_);
    if (atol_.per_component.empty()) {
      ck(ERKStepSStolerances(m, s_.rtol, atol_.uniform), "ERKStepSStolerances");
    } else {
      if (!atol_vec_) atol_vec_.reset(require(N_VClone(y_.get()), "N_VClone", t0));
      std::copy(atol_.per_component.begin(), atol_.per_component.end(), N_VGetArrayPointer(atol_vec_.get()));
      ck(ERKStepSVtolerances(m, s_.rtol, atol_vec_.get()), "ERKStepSVtolerances");
    }
    if (!ev.empty()) {
      dir_.clear();
      for (const auto& e : ev) dir_.push_back(static_cast<int>(e.direction));
      ck(ERKStepSetRootDirection(m, dir_.data()), "ERKStepSetRootDirection");
    }
  }
  void reinit(double t) override {
    check(ERKStepReset(mem_.get(), t, y_.get()), "ERKStepReset", t, cb_.message, FlagFamily::Arkode);
    t_ = t;
    steps_since_reset_ = 0;
  }
  void set_stop_time(double t_stop) override {
    check(ERKStepSetStopTime(mem_.get(), t_stop), "ERKStepSetStopTime", t_, cb_.message, FlagFamily::Arkode);
  }
  StepResult step(double t_stop) override {
    double tret = t_;
    const int flag = ERKStepEvolve(mem_.get(), t_stop, y_.get(), &tret, ARK_ONE_STEP);
    if (cb_.error) std::rethrow_exception(cb_.error);
    StepResult r;
    if (flag < 0) {
      const std::string why = cb_.failure_reason(local_error_report());  // before recovery overwrites it
      r.failed = true;
      r.t = recover(r.use_last_good);
      try {
        check(flag, "ERKStepEvolve", r.t, why, FlagFamily::Arkode);
      } catch (const SolverError& e) {
        r.message = e.what();
      }
      return r;
    }
    ++steps_since_reset_;
    last_good_t_ = tret;
    t_ = tret;
    r.t = tret;
    r.root = flag == ARK_ROOT_RETURN;
    r.at_stop = flag == ARK_TSTOP_RETURN;
    return r;
  }
  Vec y() override { return Vec(N_VGetArrayPointer(y_.get()), cb_.n); }
  ConstVec dense(double t, double) override {
    check(ERKStepGetDky(mem_.get(), t, 0, dense_.get()), "ERKStepGetDky", t, cb_.message, FlagFamily::Arkode);
    return ConstVec(N_VGetArrayPointer(dense_.get()), cb_.n);
  }
  bool finds_roots() const override { return true; }
  void root_info(std::span<int> out) override {
    check(ERKStepGetRootInfo(mem_.get(), out.data()), "ERKStepGetRootInfo", t_, cb_.message, FlagFamily::Arkode);
  }
  bool restarts_at_discontinuities() const override { return true; }
  long max_steps() const override { return s_.max_steps; }
  void too_much_work(double t) override {
    check(ARK_TOO_MUCH_WORK, "ERKStepEvolve", t,
          std::to_string(s_.max_steps) + " steps taken since the last output time (ErkSettings::max_steps); " +
              local_error_report(),
          FlagFamily::Arkode);
  }
  /// ERKStep's counters are cumulative over resets (ERKStepReset) and zeroed by ERKStepReInit:
  /// read once, at the end.
  void harvest() override {
    if (!mem_) return;
    const Counters c = counters();
    stats_->steps += c.steps - base_.steps;
    stats_->rhs_evals += c.rhs - base_.rhs;
    stats_->error_test_failures += c.etf - base_.etf;
    cb_.take_root_calls(stats_->root_evals, stats_->shared_root_evals);  // not ERKStepGetNumGEvals (CallbackData::g_calls)
    base_ = c;
  }
  std::string local_error_report() override {
    if (!mem_) return {};
    N_Vector ele = dense_.get(), w = nullptr;
    VectorOwner weights(N_VClone(y_.get()));
    w = weights.get();
    if (w == nullptr || ERKStepGetEstLocalErrors(mem_.get(), ele) != ARK_SUCCESS ||
        ERKStepGetErrWeights(mem_.get(), w) != ARK_SUCCESS)
      return {};
    return largest_weighted_errors(*problem_, ConstVec(N_VGetArrayPointer(ele), cb_.n),
                                   ConstVec(N_VGetArrayPointer(w), cb_.n));
  }

 private:
  void create(double t0, ConstVec y0) {
    mem_.reset();
    atol_vec_.reset();
    dense_.reset();
    y_.reset();
    ctx_.reset();
    n_ = y0.size();
    const auto n = static_cast<sunindextype>(y0.size());
    SUNContext raw_ctx = nullptr;
    check(SUNContext_Create(nullptr, &raw_ctx), "SUNContext_Create", t0);
    ctx_.reset(raw_ctx);
    y_.reset(require(N_VNew_Serial(n, ctx_.get()), "N_VNew_Serial", t0));
    if (!s_.stock_vector_kernels) use_fast_serial_kernels(y_.get());
    std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y_.get()));
    dense_.reset(require(N_VClone(y_.get()), "N_VClone", t0));
    mem_.reset(require(ERKStepCreate(sundials_rhs, t0, y_.get(), ctx_.get()), "ERKStepCreate", t0));
    configure(t0);
    const auto& ev = problem_->state_events;
    n_roots_ = ev.size();
    if (!ev.empty()) {
      const auto ck = [&](int flag, const char* call) { check(flag, call, t0, cb_.message, FlagFamily::Arkode); };
      ck(ERKStepRootInit(mem_.get(), static_cast<int>(ev.size()), sundials_roots), "ERKStepRootInit");
      ck(ERKStepSetNoInactiveRootWarn(mem_.get()), "ERKStepSetNoInactiveRootWarn");
    }
  }
  /// The optional inputs of this stepper's settings.
  void configure(double t0) {
    void* m = mem_.get();
    const auto ck = [&](int flag, const char* call) { check(flag, call, t0, cb_.message, FlagFamily::Arkode); };
    ck(ERKStepSetErrHandlerFn(m, sundials_error_handler, &cb_), "ERKStepSetErrHandlerFn");
    ck(ERKStepSetUserData(m, &cb_), "ERKStepSetUserData");
    if (const TableOwner t = fsal_safe_table(table_id(s_.table)))
      ck(ERKStepSetTable(m, t.get()), "ERKStepSetTable");  // copies the table
    else
      ck(ERKStepSetTableNum(m, table_id(s_.table)), "ERKStepSetTableNum");
    ck(ERKStepSetMaxNumSteps(m, s_.max_steps), "ERKStepSetMaxNumSteps");
    if (s_.h_init > 0.0) ck(ERKStepSetInitStep(m, s_.h_init), "ERKStepSetInitStep");
    if (s_.h_max > 0.0) ck(ERKStepSetMaxStep(m, s_.h_max), "ERKStepSetMaxStep");
    if (s_.adaptivity >= 0) ck(ERKStepSetAdaptivityMethod(m, s_.adaptivity, 1, 0, nullptr), "ERKStepSetAdaptivityMethod");
    if (s_.safety > 0.0) ck(ERKStepSetSafetyFactor(m, s_.safety), "ERKStepSetSafetyFactor");
    if (s_.error_bias > 0.0) ck(ERKStepSetErrorBias(m, s_.error_bias), "ERKStepSetErrorBias");
    if (s_.max_growth > 0.0) ck(ERKStepSetMaxGrowth(m, s_.max_growth), "ERKStepSetMaxGrowth");
    if (s_.max_efail_growth > 0.0) ck(ERKStepSetMaxEFailGrowth(m, s_.max_efail_growth), "ERKStepSetMaxEFailGrowth");
  }

  struct Counters {
    long steps = 0, rhs = 0, etf = 0;
  };
  Counters counters() const {
    Counters c;
    void* m = mem_.get();
    if (ERKStepGetNumSteps(m, &c.steps) != ARK_SUCCESS) c.steps = 0;
    if (ERKStepGetNumRhsEvals(m, &c.rhs) != ARK_SUCCESS) c.rhs = 0;
    if (ERKStepGetNumErrTestFails(m, &c.etf) != ARK_SUCCESS) c.etf = 0;
    return c;
  }

  double recover(bool& use_last_good) {
    // The last completed step's end, not ERKStepGetCurrentTime: after a failed attempt that is
    // the rejected trial time, beyond the state ERKStepGetDky can give.
    if (steps_since_reset_ > 0 && ERKStepGetDky(mem_.get(), last_good_t_, 0, y_.get()) == ARK_SUCCESS)
      return last_good_t_;
    use_last_good = true;
    return t_;
  }

  ErkSettings s_;
  std::unique_ptr<SharedEvaluation> shared_;  ///< the last run's (kept for the next); before cb_, which points to it
  std::vector<double> check_;                  ///< validate_shared_evaluation's buffer
  CallbackData cb_;
  double t_ = 0.0, last_good_t_ = 0.0;
  long steps_since_reset_ = 0;
  std::size_t n_ = 0, n_roots_ = 0;
  Counters base_;
  AbsTolerance atol_;
  std::vector<int> dir_;
  ContextOwner ctx_;
  VectorOwner y_, dense_, atol_vec_;
  ErkMemOwner mem_;
};

}  // namespace
}  // namespace detail

IntegrationResult integrate_erk(const Problem& p, const ErkSettings& s, const Recorder& rec) {
  detail::validate_problem(p);
  validate_erk_settings(s);
  detail::ErkStepper st(s);
  return detail::drive(p, st, rec);
}

std::unique_ptr<detail::Stepper> detail::make_erk_stepper(const ErkSettings& s) {
  validate_erk_settings(s);
  return std::make_unique<ErkStepper>(s);
}

}  // namespace balsim
