#include "calibration/calibrate/validation.hpp"

#include <algorithm>

namespace bpmcal::calib {

int validation_runs(const CalibrationSpec& spec) { return spec.validation.candidates; }

ValidationResult run_validation(Evaluator& ev, const CalibrationSpec& spec) {
  ValidationResult vr;
  if (!ev.best()) return vr;
  vr.chosen = *ev.best();
  if (spec.validation.candidates <= 0) return vr;

  std::vector<const EvaluationResult*> pool;
  for (const auto& e : ev.history())
    if (ev.in_subspace(e)) pool.push_back(&e);
  std::stable_sort(pool.begin(), pool.end(),
                   [](const EvaluationResult* a, const EvaluationResult* b) { return a->objective < b->objective; });
  if (static_cast<int>(pool.size()) > spec.validation.candidates) pool.resize(static_cast<std::size_t>(spec.validation.candidates));

  vr.ran = true;
  vr.seed = spec.validation_seed();
  vr.tests = static_cast<int>(ev.validation_plan().size());
  int chosen = -1;
  std::vector<EvaluationResult> pooled;
  for (const EvaluationResult* e : pool) {
    const EvaluationResult p = ev.validate(*e);
    ValidationCandidate c;
    c.seq = e->seq;
    c.stage = e->stage;
    c.plan_objective = e->objective;
    c.validation_objective = p.validation_objective;
    c.pooled_objective = p.objective;
    vr.candidates.push_back(c);
    pooled.push_back(p);
    // Strictly lower: a tie keeps the better plan objective (the earlier in this order).
    if (chosen < 0 || p.objective < pooled[static_cast<std::size_t>(chosen)].objective)
      chosen = static_cast<int>(pooled.size()) - 1;
  }
  vr.candidates[static_cast<std::size_t>(chosen)].chosen = true;
  vr.chosen = pooled[static_cast<std::size_t>(chosen)];
  return vr;
}

}  // namespace bpmcal::calib
