#pragma once
// Evaluates one sample of a study: the base design with the sample's parameters applied,
// measured by the study's model. Never throws for a bad design: a design that cannot be
// built, solved, or finished within the time limit comes back with its status and reason.
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "softdrone/study/study_spec.hpp"
#include "softdrone/study/study_table.hpp"

namespace softdrone {

// A per-evaluation wall-clock limit. Long-running models poll expired() and stop; the runner
// also marks an evaluation that returned after its deadline as a timeout.
struct Deadline {
  std::chrono::steady_clock::time_point at = std::chrono::steady_clock::time_point::max();
  static Deadline after(double seconds);
  bool expired() const { return std::chrono::steady_clock::now() > at; }
};

// Thrown by a model that gave up at its deadline.
class DeadlineExceeded : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown by a model for a design that can be built but not meshed or solved: the row is
// recorded as infeasible with what() as its reason.
class InfeasibleDesign : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Evaluation {
  RowStatus status = RowStatus::ok;
  std::string reason;
  std::vector<double> metrics;  // in StudySpec::metrics order; NaN where not computed
};

// The FEM model of a study (fingertip stiffness, closing tension, FEM reach). The built-in one is
// fem_study_metrics (study/fem_study_model.hpp); tests may install another. Returns the metric
// values in SPEC.metrics order.
using FemStudyModel = std::function<std::vector<double>(
    const StudySpec& spec, const StudyDesign& design, const Deadline& deadline)>;
void set_fem_study_model(FemStudyModel model);
bool has_fem_study_model();

// Evaluates sample INDEX of SPEC (parameters = SPEC.samples[INDEX]).
Evaluation evaluate_sample(const StudySpec& spec, long long index, const Deadline& deadline);

// The metrics of DESIGN under SPEC's model (used for reference designs in summaries).
Evaluation evaluate_design(const StudySpec& spec, const StudyDesign& design, long long index,
                           const Deadline& deadline);

}  // namespace softdrone
