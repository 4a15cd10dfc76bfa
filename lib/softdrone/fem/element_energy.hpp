#pragma once
// The element-energy interface of the FEM (ipc-toolkit habit): every energy term is a set of
// elements, each a function of the positions of its own few nodes with value, gradient and
// Hessian. One shared routine (sparse_assembler.hpp) assembles the global versions.
#include <span>

namespace softdrone {

class ElementEnergy {
 public:
  virtual ~ElementEnergy() = default;
  virtual int num_elements() const = 0;
  // The global node indices of element E, in the order of its local coordinates.
  virtual std::span<const int> element_nodes(int e) const = 0;
  // Energy (J) of element E at local coordinates X (3 per node, node-major: x0 y0 z0 x1 ...).
  // When non-null, writes the gradient (3n) and the Hessian (3n by 3n, column-major); with
  // PROJECT_PSD the Hessian is replaced by a positive semi-definite approximation.
  // Returns +inf (derivatives untouched) where the energy is undefined (inverted tets).
  virtual double element_eval(int e, const double* x, double* gradient, double* hessian,
                              bool project_psd) const = 0;
};

}  // namespace softdrone
