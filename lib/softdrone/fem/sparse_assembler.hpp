#pragma once
// The one assembly routine shared by all energy terms (ipc-toolkit habit). The sparsity pattern
// (lower triangle of the 3N x 3N Hessian, every diagonal entry included) is built once, in the
// constructor. Evaluation runs the element kernels in parallel (OpenMP), each writing into its
// own precomputed slots, and then gathers every global entry from its slots in a fixed order:
// results are bitwise identical for any number of threads.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "softdrone/fem/element_energy.hpp"

namespace softdrone {

class SparseAssembler {
 public:
  // TERMS are not owned and must outlive the assembler; element node indices must lie in
  // [0, NUM_NODES) (InputError otherwise). Positions are 3N vectors, node-major (x0 y0 z0 x1 ..).
  SparseAssembler(int num_nodes, std::vector<const ElementEnergy*> terms);

  int num_dofs() const { return 3 * m_num_nodes; }
  // The summed energy (J); +inf if any element is undefined (an inverted tet).
  double energy(const Eigen::VectorXd& positions) const;
  // Energy, and the gradient (J/m) into GRADIENT (resized to 3N).
  double gradient(const Eigen::VectorXd& positions, Eigen::VectorXd& gradient) const;
  // Energy, gradient (if non-null) and the Hessian's lower triangle into HESSIAN (which keeps
  // the fixed pattern; resized on first use). PROJECT_PSD projects every element Hessian.
  double hessian(const Eigen::VectorXd& positions, bool project_psd,
                 Eigen::SparseMatrix<double>& hessian, Eigen::VectorXd* gradient = nullptr) const;
  // The pattern (lower triangle, values zero). The Hessian's gather maps and buffers are built
  // at the first pattern() or hessian() (a model that only needs energies and gradients, e.g.
  // a reduced model's certificate, never pays for them); not thread-safe before that.
  const Eigen::SparseMatrix<double>& pattern() const {
    build_hessian_maps();
    return m_pattern;
  }
  bool hessian_maps_built() const { return m_hessian_ready; }
  // Sum of |element energy| of the last evaluation (J): the scale of its round-off.
  double last_energy_magnitude() const { return m_energy_magnitude; }

 private:
  struct Element {
    const ElementEnergy* term;
    int index;
    int size;          // 3 * #nodes
    int node_offset;   // into m_nodes
    int grad_offset;   // into m_grad_buffer
    long hess_offset;  // into m_hess_buffer
  };
  // Runs every element kernel (in parallel) into the buffers; returns the energy.
  double evaluate(const Eigen::VectorXd& positions, bool want_gradient, bool want_hessian,
                  bool project_psd) const;
  void gather_gradient(Eigen::VectorXd& gradient) const;
  void build_hessian_maps() const;

  int m_num_nodes;
  std::vector<Element> m_elements;
  std::vector<int> m_nodes;
  int m_max_size = 0;
  // gradient dof r sums m_grad_buffer[m_grad_src[m_grad_ptr[r] .. m_grad_ptr[r+1])]
  std::vector<int> m_grad_ptr, m_grad_src;
  // Hessian nonzero k sums m_hess_buffer[m_hess_src[m_hess_ptr[k] .. m_hess_ptr[k+1])]
  long m_hess_size = 0;  // local Hessian entries over all elements
  mutable bool m_hessian_ready = false;
  mutable std::vector<long> m_hess_ptr, m_hess_src;
  mutable Eigen::SparseMatrix<double> m_pattern;
  mutable double m_energy_magnitude = 0.0;
  mutable std::vector<double> m_energy_buffer, m_grad_buffer, m_hess_buffer;
};

}  // namespace softdrone
