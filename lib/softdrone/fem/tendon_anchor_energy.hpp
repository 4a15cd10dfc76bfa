#pragma once
// Tendon anchors: a tendon's whole tension acts on its attachment node (the via points between
// cancel on a straight run, Sec. 2.2.2), a point load that crushes the tets around it at high
// tension (a Design 2 finger with both tendons at 150 mm: the first segment pulled to zero
// length, the solve stalls; docs/fem.md "Tendon anchors").
// An anchor ties the attachment node to the weighted centre of the nodes around it, as an
// embedded washer would: E = k/2 |y_a - sum_i w_i y_i|^2 with sum_i w_i = 1 and
// sum_i w_i x_i = x_a at rest, so it is zero at rest and under every rigid motion and spreads
// the tension over the anchor's nodes.
#include <Eigen/Core>
#include <span>
#include <vector>

#include "softdrone/fem/element_energy.hpp"

namespace softdrone {

struct TendonAnchor {
  int attachment = 0;
  std::vector<int> nodes;       // the nodes around it (without it)
  std::vector<double> weights;  // one per node, summing to 1, centred on the attachment at rest
};

// The anchor of node ATTACHMENT of the rest positions NODES (rows): every other node within
// RADIUS (m) or, when fewer than four are that close (a coarse mesh), the other nodes of the
// ELEMENTS (rows of node indices) that hold it; weighted as close to uniformly as centring them
// on it allows. Throws ComputationError if they cannot be centred on it.
TendonAnchor anchor_around(const Eigen::MatrixXd& nodes, const Eigen::MatrixXi& elements,
                           int attachment, double radius);

class TendonAnchorEnergy final : public ElementEnergy {
 public:
  // STIFFNESS k (N/m) > 0 (InputError otherwise).
  TendonAnchorEnergy(std::vector<TendonAnchor> anchors, double stiffness);

  int num_elements() const override { return static_cast<int>(m_anchors.size()); }
  std::span<const int> element_nodes(int e) const override {
    return m_element_nodes[static_cast<std::size_t>(e)];
  }
  double element_eval(int e, const double* x, double* gradient, double* hessian,
                      bool project_psd) const override;
  const std::vector<TendonAnchor>& anchors() const { return m_anchors; }
  double stiffness() const { return m_stiffness; }

 private:
  std::vector<TendonAnchor> m_anchors;
  std::vector<std::vector<int>> m_element_nodes;  // attachment, then the anchor's nodes
  double m_stiffness;
};

}  // namespace softdrone
