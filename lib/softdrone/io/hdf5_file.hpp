#pragma once
// A small RAII wrapper over the HDF5 C API for the result layouts of docs/architecture.md:
// datasets are created with their intermediate groups ("mesh/nodes"), matrices are stored
// row-major with their Eigen shape (N x 3 stays N x 3 in h5py).
#include <hdf5.h>

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace softdrone {

using MatrixXdRow = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MatrixXiRow = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class Hdf5File {
 public:
  enum class Mode { create, read, read_write };
  // create truncates; read and read_write require an existing file (ComputationError otherwise).
  Hdf5File(const std::filesystem::path& path, Mode mode);
  ~Hdf5File();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  void write(const std::string& name, const Eigen::MatrixXd& matrix);
  void write(const std::string& name, const Eigen::MatrixXi& matrix);
  void write(const std::string& name, const std::vector<double>& values);
  void write(const std::string& name, const std::vector<int>& values);
  // Attributes on the object OBJECT ("/" for the file, or a dataset or group path).
  void write_attribute(const std::string& object, const std::string& name, double value);
  void write_attribute(const std::string& object, const std::string& name, long long value);
  void write_attribute(const std::string& object, const std::string& name,
                       const std::string& value);

  bool exists(const std::string& name) const;
  // Whether the object OBJECT (which must exist) has the attribute NAME.
  bool has_attribute(const std::string& object, const std::string& name) const;
  Eigen::MatrixXd read_matrix(const std::string& name) const;
  Eigen::MatrixXi read_int_matrix(const std::string& name) const;
  std::string read_string_attribute(const std::string& object, const std::string& name) const;
  double read_double_attribute(const std::string& object, const std::string& name) const;
  long long read_int_attribute(const std::string& object, const std::string& name) const;

  hid_t id() const { return m_file; }

 private:
  void write_raw(const std::string& name, hid_t type, const void* data, hsize_t rows, hsize_t cols,
                 int rank);
  hid_t open_object(const std::string& object) const;
  std::filesystem::path m_path;
  hid_t m_file = -1;
};

}  // namespace softdrone
