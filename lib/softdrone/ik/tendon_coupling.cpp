#include "softdrone/ik/tendon_coupling.hpp"

#include <algorithm>
#include <stdexcept>

namespace softdrone::ik {

TendonCoupling TendonCoupling::thesis_default(int finger_count) {
  if (finger_count < 2 || finger_count % 2 != 0) {
    throw std::invalid_argument("tendon coupling: finger_count must be even and >= 2");
  }
  const int pairs = finger_count / 2;
  std::vector<int> groups;
  for (int finger = 0; finger < finger_count; ++finger) {
    const int pair = finger / 2;
    groups.push_back(pairs + pair);  // flexor, y < 0
    groups.push_back(pairs + pair);  // flexor, y > 0
    groups.push_back(pair);          // extensor, y < 0
    groups.push_back(pair);          // extensor, y > 0
  }
  return from_groups(groups);
}

TendonCoupling TendonCoupling::from_groups(std::vector<int> groups) {
  if (groups.empty()) throw std::invalid_argument("tendon coupling: no tendons");
  const int max_group = *std::max_element(groups.begin(), groups.end());
  std::vector<bool> used(static_cast<std::size_t>(max_group + 1), false);
  for (int g : groups) {
    if (g < 0) throw std::invalid_argument("tendon coupling: negative group");
    used[static_cast<std::size_t>(g)] = true;
  }
  for (std::size_t g = 0; g < used.size(); ++g) {
    if (!used[g]) {
      throw std::invalid_argument(
          "tendon coupling: groups must be numbered 0, 1, ... without "
          "gaps; group " +
          std::to_string(g) + " has no tendon");
    }
  }
  TendonCoupling c;
  c.m_groups = std::move(groups);
  c.m_num_groups = max_group + 1;
  return c;
}

Eigen::VectorXd TendonCoupling::expand(const Eigen::VectorXd& group_lengths) const {
  if (group_lengths.size() != m_num_groups) {
    throw std::invalid_argument("tendon coupling: expected " + std::to_string(m_num_groups) +
                                " group lengths");
  }
  Eigen::VectorXd l(num_tendons());
  for (int t = 0; t < num_tendons(); ++t) l[t] = group_lengths[group(t)];
  return l;
}

Eigen::VectorXd TendonCoupling::reduce(const Eigen::VectorXd& tendon_gradient) const {
  if (tendon_gradient.size() != num_tendons()) {
    throw std::invalid_argument("tendon coupling: expected " + std::to_string(num_tendons()) +
                                " per-tendon values");
  }
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m_num_groups);
  for (int t = 0; t < num_tendons(); ++t) g[group(t)] += tendon_gradient[t];
  return g;
}

Eigen::MatrixXd TendonCoupling::matrix() const {
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(num_tendons(), m_num_groups);
  for (int t = 0; t < num_tendons(); ++t) b(t, group(t)) = 1.0;
  return b;
}

std::string TendonCoupling::describe() const {
  std::string s;
  for (int g = 0; g < m_num_groups; ++g) {
    s += (g ? "; group " : "group ") + std::to_string(g) + ":";
    for (int t = 0; t < num_tendons(); ++t) {
      if (group(t) == g) s += " " + std::to_string(t);
    }
  }
  return s;
}

}  // namespace softdrone::ik
