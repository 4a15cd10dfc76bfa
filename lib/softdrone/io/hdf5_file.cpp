#include "softdrone/io/hdf5_file.hpp"

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {
void check(herr_t status, const std::string& what) {
  if (status < 0) throw ComputationError("HDF5: " + what + " failed");
}
}  // namespace

Hdf5File::Hdf5File(const std::filesystem::path& path, Mode mode) : m_path(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by our exceptions
  if (mode == Mode::create) {
    m_file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  } else {
    m_file = H5Fopen(path.c_str(), mode == Mode::read ? H5F_ACC_RDONLY : H5F_ACC_RDWR, H5P_DEFAULT);
  }
  if (m_file < 0) throw ComputationError("HDF5: cannot open " + path.string());
}

Hdf5File::~Hdf5File() {
  if (m_file >= 0) H5Fclose(m_file);
}

void Hdf5File::write_raw(const std::string& name, hid_t type, const void* data, hsize_t rows,
                         hsize_t cols, int rank) {
  const hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(rank, dims, nullptr);
  const hid_t links = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(links, 1);
  const hid_t set = H5Dcreate2(m_file, name.c_str(), type, space, links, H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(links);
  H5Sclose(space);
  if (set < 0) throw ComputationError("HDF5: cannot create dataset " + name);
  const herr_t status =
      (rows * cols == 0) ? 0 : H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(set);
  check(status, "writing " + name);
}

void Hdf5File::write(const std::string& name, const Eigen::MatrixXd& matrix) {
  const MatrixXdRow row = matrix;
  write_raw(name, H5T_NATIVE_DOUBLE, row.data(), static_cast<hsize_t>(row.rows()),
            static_cast<hsize_t>(row.cols()), 2);
}

void Hdf5File::write(const std::string& name, const Eigen::MatrixXi& matrix) {
  const MatrixXiRow row = matrix;
  write_raw(name, H5T_NATIVE_INT, row.data(), static_cast<hsize_t>(row.rows()),
            static_cast<hsize_t>(row.cols()), 2);
}

void Hdf5File::write(const std::string& name, const std::vector<double>& values) {
  write_raw(name, H5T_NATIVE_DOUBLE, values.data(), values.size(), 1, 1);
}

void Hdf5File::write(const std::string& name, const std::vector<int>& values) {
  write_raw(name, H5T_NATIVE_INT, values.data(), values.size(), 1, 1);
}

hid_t Hdf5File::open_object(const std::string& object) const {
  const hid_t id = H5Oopen(m_file, object.c_str(), H5P_DEFAULT);
  if (id < 0) throw ComputationError("HDF5: no object " + object + " in " + m_path.string());
  return id;
}

namespace {
void write_scalar_attribute(hid_t object, const std::string& name, hid_t type, const void* value) {
  if (H5Aexists(object, name.c_str()) > 0) H5Adelete(object, name.c_str());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t status = H5Awrite(attr, type, value);
  H5Aclose(attr);
  H5Sclose(space);
  check(status, "writing attribute " + name);
}
}  // namespace

void Hdf5File::write_attribute(const std::string& object, const std::string& name, double value) {
  const hid_t id = open_object(object);
  write_scalar_attribute(id, name, H5T_NATIVE_DOUBLE, &value);
  H5Oclose(id);
}

void Hdf5File::write_attribute(const std::string& object, const std::string& name,
                               long long value) {
  const hid_t id = open_object(object);
  write_scalar_attribute(id, name, H5T_NATIVE_LLONG, &value);
  H5Oclose(id);
}

void Hdf5File::write_attribute(const std::string& object, const std::string& name,
                               const std::string& value) {
  const hid_t id = open_object(object);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  write_scalar_attribute(id, name, type, value.c_str());
  H5Tclose(type);
  H5Oclose(id);
}

bool Hdf5File::exists(const std::string& name) const {
  // Check every prefix so that a missing intermediate group is not an error.
  std::size_t pos = 0;
  while ((pos = name.find('/', pos + 1)) != std::string::npos) {
    if (H5Lexists(m_file, name.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return H5Lexists(m_file, name.c_str(), H5P_DEFAULT) > 0;
}

namespace {
template <class Matrix>
Matrix read_dataset(hid_t file, const std::string& name, hid_t type, const std::string& path) {
  const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (set < 0) throw ComputationError("HDF5: no dataset " + name + " in " + path);
  const hid_t space = H5Dget_space(set);
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_ndims(space);
  H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  if (rank < 1 || rank > 2) {
    H5Dclose(set);
    throw ComputationError("HDF5: dataset " + name + " is not 1-D or 2-D");
  }
  Eigen::Matrix<typename Matrix::Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row(
      static_cast<Eigen::Index>(dims[0]), static_cast<Eigen::Index>(rank == 2 ? dims[1] : 1));
  herr_t status = 0;
  if (row.size() > 0) status = H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, row.data());
  H5Dclose(set);
  check(status, "reading " + name);
  return row;
}
}  // namespace

Eigen::MatrixXd Hdf5File::read_matrix(const std::string& name) const {
  return read_dataset<Eigen::MatrixXd>(m_file, name, H5T_NATIVE_DOUBLE, m_path.string());
}

Eigen::MatrixXi Hdf5File::read_int_matrix(const std::string& name) const {
  return read_dataset<Eigen::MatrixXi>(m_file, name, H5T_NATIVE_INT, m_path.string());
}

std::string Hdf5File::read_string_attribute(const std::string& object,
                                            const std::string& name) const {
  const hid_t id = open_object(object);
  const hid_t attr = H5Aopen(id, name.c_str(), H5P_DEFAULT);
  if (attr < 0) {
    H5Oclose(id);
    throw ComputationError("HDF5: no attribute " + name + " on " + object);
  }
  const hid_t type = H5Aget_type(attr);
  std::string value(H5Tget_size(type), '\0');
  const hid_t mem = H5Tcopy(H5T_C_S1);
  H5Tset_size(mem, value.size());
  const herr_t status = H5Aread(attr, mem, value.data());
  H5Tclose(mem);
  H5Tclose(type);
  H5Aclose(attr);
  H5Oclose(id);
  check(status, "reading attribute " + name);
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

namespace {
template <class T>
T read_scalar_attribute(hid_t id, const std::string& object, const std::string& name, hid_t type) {
  const hid_t attr = H5Aopen(id, name.c_str(), H5P_DEFAULT);
  if (attr < 0) {
    H5Oclose(id);
    throw ComputationError("HDF5: no attribute " + name + " on " + object);
  }
  T value{};
  const herr_t status = H5Aread(attr, type, &value);
  H5Aclose(attr);
  H5Oclose(id);
  check(status, "reading attribute " + name);
  return value;
}
}  // namespace

bool Hdf5File::has_attribute(const std::string& object, const std::string& name) const {
  const hid_t id = open_object(object);
  const htri_t found = H5Aexists(id, name.c_str());
  H5Oclose(id);
  return found > 0;
}

double Hdf5File::read_double_attribute(const std::string& object, const std::string& name) const {
  return read_scalar_attribute<double>(open_object(object), object, name, H5T_NATIVE_DOUBLE);
}

long long Hdf5File::read_int_attribute(const std::string& object, const std::string& name) const {
  return read_scalar_attribute<long long>(open_object(object), object, name, H5T_NATIVE_LLONG);
}

}  // namespace softdrone
