#pragma once
// A FingertipModel that stops an optimizer at its next equilibrium once Ctrl-C was pressed:
// solve() throws, which ends the optimization at once (the optimizer layer reports a failed
// objective), instead of the optimizer trying trial point after trial point, each of them
// cancelled at its first Newton iteration.
#include <functional>
#include <stdexcept>

#include "softdrone/ik/fingertip_model.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone::python {

class CancellableModel : public ik::FingertipModel {
 public:
  CancellableModel(ik::FingertipModel& model, std::function<bool()> cancelled)
      : m_model(model), m_cancelled(std::move(cancelled)) {}

  int num_rest_lengths() const override { return m_model.num_rest_lengths(); }
  int num_fingertips() const override { return m_model.num_fingertips(); }
  bool solve(const Eigen::VectorXd& rest_lengths, const ik::BaseState& base) override {
    if (m_cancelled()) throw ComputationError("interrupted");
    return m_model.solve(rest_lengths, base);
  }
  Eigen::MatrixXd fingertips() const override { return m_model.fingertips(); }
  Eigen::VectorXd adjoint_gradient(const Eigen::MatrixXd& dc) override {
    return m_model.adjoint_gradient(dc);
  }
  Eigen::MatrixXd fingertip_jacobian() override { return m_model.fingertip_jacobian(); }
  void set_trial_mode(bool on) override { m_model.set_trial_mode(on); }
  Eigen::VectorXd taut_lengths() const override { return m_model.taut_lengths(); }
  int equilibrium_solves() const override { return m_model.equilibrium_solves(); }
  std::string last_error() const override { return m_model.last_error(); }
  VtuGrid grid() override { return m_model.grid(); }

 private:
  ik::FingertipModel& m_model;
  std::function<bool()> m_cancelled;
};

}  // namespace softdrone::python
