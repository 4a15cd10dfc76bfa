#include "softdrone/study/study_table.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/hdf5_file.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"

namespace softdrone {
namespace {

constexpr const char* kGroup = "study";
constexpr const char* kRows = "study/rows";
constexpr hsize_t kChunkRows = 32;
// Byte layout of one row in memory (and in the file, as a native compound type).
constexpr std::size_t kIndexOffset = 0;
constexpr std::size_t kStatusOffset = 8;
constexpr std::size_t kTimeOffset = 16;
constexpr std::size_t kReasonOffset = 24;
constexpr std::size_t kValuesOffset = kReasonOffset + kReasonBytes;

std::size_t row_bytes(std::size_t columns) {
  return kValuesOffset + 8 * columns;
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw ComputationError("HDF5: " + what + " failed");
}

// The compound type of a row; the caller closes it.
hid_t row_type(const std::vector<std::string>& columns) {
  const hid_t type = H5Tcreate(H5T_COMPOUND, row_bytes(columns.size()));
  const hid_t reason = H5Tcopy(H5T_C_S1);
  H5Tset_size(reason, kReasonBytes);
  H5Tset_strpad(reason, H5T_STR_NULLTERM);
  check(H5Tinsert(type, "index", kIndexOffset, H5T_NATIVE_LLONG), "row type");
  check(H5Tinsert(type, "status", kStatusOffset, H5T_NATIVE_INT), "row type");
  check(H5Tinsert(type, "time_s", kTimeOffset, H5T_NATIVE_DOUBLE), "row type");
  check(H5Tinsert(type, "reason", kReasonOffset, reason), "row type");
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (H5Tinsert(type, columns[c].c_str(), kValuesOffset + 8 * c, H5T_NATIVE_DOUBLE) < 0) {
      H5Tclose(reason);
      H5Tclose(type);
      throw ComputationError("HDF5: cannot add column \"" + columns[c] + "\" (duplicate name?)");
    }
  }
  H5Tclose(reason);
  return type;
}

void pack(const StudyRow& row, unsigned char* out, std::size_t columns) {
  std::memset(out, 0, row_bytes(columns));
  const long long index = row.index;
  const int status = static_cast<int>(row.status);
  std::memcpy(out + kIndexOffset, &index, 8);
  std::memcpy(out + kStatusOffset, &status, 4);
  std::memcpy(out + kTimeOffset, &row.time_s, 8);
  std::memcpy(out + kReasonOffset, row.reason.data(),
              std::min(row.reason.size(), kReasonBytes - 1));
  for (std::size_t c = 0; c < columns; ++c) {
    const double v = c < row.values.size() ? row.values[c] : std::nan("");
    std::memcpy(out + kValuesOffset + 8 * c, &v, 8);
  }
}

StudyRow unpack(const unsigned char* in, std::size_t columns) {
  StudyRow row;
  int status = 0;
  std::memcpy(&row.index, in + kIndexOffset, 8);
  std::memcpy(&status, in + kStatusOffset, 4);
  std::memcpy(&row.time_s, in + kTimeOffset, 8);
  const char* reason = reinterpret_cast<const char*>(in + kReasonOffset);
  row.reason.assign(reason, strnlen(reason, kReasonBytes));
  row.status = static_cast<RowStatus>(status);
  row.values.resize(columns);
  for (std::size_t c = 0; c < columns; ++c)
    std::memcpy(&row.values[c], in + kValuesOffset + 8 * c, 8);
  return row;
}

void write_header(Hdf5File& file, const StudyTableHeader& h) {
  if (!file.exists(kGroup)) {
    const hid_t group = H5Gcreate2(file.id(), kGroup, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (group < 0) throw ComputationError("HDF5: cannot create group study");
    H5Gclose(group);
  }
  file.write_attribute(kGroup, "name", h.name);
  file.write_attribute(kGroup, "model", h.model);
  file.write_attribute(kGroup, "fingerprint", h.fingerprint);
  file.write_attribute(kGroup, "columns", nlohmann::json(h.columns).dump());
  file.write_attribute(kGroup, "parameter_count", static_cast<long long>(h.parameter_count));
  file.write_attribute(kGroup, "sample_count", h.sample_count);
  file.write_attribute(kGroup, "shard", h.shard);
  file.write_attribute(kGroup, "complete", static_cast<long long>(h.complete ? 1 : 0));
  file.write_attribute(kGroup, "spec", h.spec_json.empty() ? std::string("{}") : h.spec_json);
  file.write_attribute(kGroup, "spec_file", h.spec_file);
}

StudyTableHeader read_header(const Hdf5File& file) {
  StudyTableHeader h;
  h.name = file.read_string_attribute(kGroup, "name");
  h.model = file.read_string_attribute(kGroup, "model");
  h.fingerprint = file.read_string_attribute(kGroup, "fingerprint");
  h.columns = nlohmann::json::parse(file.read_string_attribute(kGroup, "columns"))
                  .get<std::vector<std::string>>();
  h.parameter_count = static_cast<int>(file.read_int_attribute(kGroup, "parameter_count"));
  h.sample_count = file.read_int_attribute(kGroup, "sample_count");
  h.shard = file.read_string_attribute(kGroup, "shard");
  h.complete = file.read_int_attribute(kGroup, "complete") != 0;
  h.spec_json = file.read_string_attribute(kGroup, "spec");
  h.spec_file = file.read_string_attribute(kGroup, "spec_file");
  return h;
}

hid_t create_rows(hid_t file, const std::vector<std::string>& columns) {
  const hsize_t dims[1] = {0};
  const hsize_t max_dims[1] = {H5S_UNLIMITED};
  const hid_t space = H5Screate_simple(1, dims, max_dims);
  const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
  const hsize_t chunk[1] = {kChunkRows};
  H5Pset_chunk(props, 1, chunk);
  const hid_t type = row_type(columns);
  const hid_t set = H5Dcreate2(file, kRows, type, space, H5P_DEFAULT, props, H5P_DEFAULT);
  H5Tclose(type);
  H5Pclose(props);
  H5Sclose(space);
  if (set < 0) throw ComputationError("HDF5: cannot create dataset study/rows");
  return set;
}

std::vector<StudyRow> read_rows(hid_t set, const std::vector<std::string>& columns) {
  const hid_t space = H5Dget_space(set);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  H5Sclose(space);
  std::vector<StudyRow> rows;
  if (n == 0) return rows;
  const std::size_t bytes = row_bytes(columns.size());
  std::vector<unsigned char> buffer(bytes * n);
  const hid_t type = row_type(columns);
  const herr_t status = H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data());
  H5Tclose(type);
  check(status, "reading study/rows");
  rows.reserve(n);
  for (hsize_t i = 0; i < n; ++i) rows.push_back(unpack(buffer.data() + bytes * i, columns.size()));
  return rows;
}

void append_rows(hid_t set, const std::vector<std::string>& columns,
                 const std::vector<StudyRow>& rows, hsize_t& size) {
  if (rows.empty()) return;
  const std::size_t bytes = row_bytes(columns.size());
  std::vector<unsigned char> buffer(bytes * rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    pack(rows[i], buffer.data() + bytes * i, columns.size());
  const hsize_t count[1] = {rows.size()};
  const hsize_t extent[1] = {size + rows.size()};
  check(H5Dset_extent(set, extent), "extending study/rows");
  const hid_t file_space = H5Dget_space(set);
  const hsize_t start[1] = {size};
  H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const hid_t mem_space = H5Screate_simple(1, count, nullptr);
  const hid_t type = row_type(columns);
  const herr_t status = H5Dwrite(set, type, mem_space, file_space, H5P_DEFAULT, buffer.data());
  H5Tclose(type);
  H5Sclose(mem_space);
  H5Sclose(file_space);
  check(status, "writing study/rows");
  size += rows.size();
}

}  // namespace

const char* to_string(RowStatus status) {
  switch (status) {
    case RowStatus::ok:
      return "ok";
    case RowStatus::infeasible:
      return "infeasible";
    case RowStatus::timeout:
      return "timeout";
    case RowStatus::failed:
      return "failed";
  }
  return "?";
}

StudyTable read_study_table(const std::filesystem::path& path) {
  Hdf5File file(path, Hdf5File::Mode::read);
  if (!file.exists(kRows))
    throw ComputationError(path.string() + ": not a study table (no study/rows)");
  StudyTable table;
  table.header = read_header(file);
  const hid_t set = H5Dopen2(file.id(), kRows, H5P_DEFAULT);
  if (set < 0) throw ComputationError("HDF5: cannot open study/rows in " + path.string());
  try {
    table.rows = read_rows(set, table.header.columns);
  } catch (...) {
    H5Dclose(set);
    throw;
  }
  H5Dclose(set);
  return table;
}

void write_study_table(const std::filesystem::path& path, const StudyTable& table) {
  std::vector<StudyRow> rows = table.rows;
  std::stable_sort(rows.begin(), rows.end(),
                   [](const StudyRow& a, const StudyRow& b) { return a.index < b.index; });
  write_atomically(path, [&](const std::filesystem::path& temporary) {
    Hdf5File file(temporary, Hdf5File::Mode::create);
    write_header(file, table.header);
    const hid_t set = create_rows(file.id(), table.header.columns);
    hsize_t size = 0;
    try {
      append_rows(set, table.header.columns, rows, size);
    } catch (...) {
      H5Dclose(set);
      throw;
    }
    H5Dclose(set);
  });
}

struct StudyTableWriter::Impl {
  std::unique_ptr<Hdf5File> file;
  hid_t set = -1;
  hsize_t size = 0;
  std::vector<std::string> columns;
};

StudyTableWriter::StudyTableWriter(const std::filesystem::path& path,
                                   const StudyTableHeader& header)
    : m_impl(std::make_unique<Impl>()) {
  namespace fs = std::filesystem;
  m_impl->columns = header.columns;
  if (fs::exists(path)) {
    StudyTable existing;
    bool readable = true;
    std::string problem;
    try {
      existing = read_study_table(path);
    } catch (const std::exception& e) {
      readable = false;
      problem = e.what();
    }
    if (readable) {
      if (existing.header.fingerprint != header.fingerprint ||
          existing.header.columns != header.columns) {
        throw InputError(path, "",
                         "holds the results of a different study (or a changed study file "
                         "or base design); pass another --out, or delete it to start over");
      }
      if (existing.header.shard != header.shard) {
        throw InputError(path, "",
                         "holds shard " + existing.header.shard + " of this study, not " +
                             header.shard + "; pass another --out");
      }
      m_existing = std::move(existing.rows);
    } else {
      // A file damaged by a kill in the middle of a flush: its rows are recomputed.
      const fs::path aside = path.string() + ".damaged";
      log_info("warning: " + path.string() + " is not readable (" + problem + "); moved to " +
               aside.string() + " and starting over");
      fs::rename(path, aside);
    }
  }
  if (fs::exists(path)) {
    m_impl->file = std::make_unique<Hdf5File>(path, Hdf5File::Mode::read_write);
    m_impl->set = H5Dopen2(m_impl->file->id(), kRows, H5P_DEFAULT);
    if (m_impl->set < 0) throw ComputationError("HDF5: cannot open study/rows in " + path.string());
    m_impl->size = m_existing.size();
  } else {
    if (path.has_parent_path()) fs::create_directories(path.parent_path());
    m_impl->file = std::make_unique<Hdf5File>(path, Hdf5File::Mode::create);
    write_header(*m_impl->file, header);
    m_impl->set = create_rows(m_impl->file->id(), header.columns);
    check(H5Fflush(m_impl->file->id(), H5F_SCOPE_GLOBAL), "flushing " + path.string());
  }
}

StudyTableWriter::~StudyTableWriter() {
  try {
    close();
  } catch (...) {
  }
}

void StudyTableWriter::append(const StudyRow& row) {
  append(std::vector<StudyRow>{row});
}

void StudyTableWriter::append(const std::vector<StudyRow>& rows) {
  append_rows(m_impl->set, m_impl->columns, rows, m_impl->size);
  check(H5Fflush(m_impl->file->id(), H5F_SCOPE_GLOBAL), "flushing the study table");
}

void StudyTableWriter::close() {
  if (m_impl && m_impl->set >= 0) {
    H5Dclose(m_impl->set);
    m_impl->set = -1;
    m_impl->file.reset();
  }
}

void write_study_csv(const std::filesystem::path& path, const StudyTable& table) {
  std::ostringstream out;
  out << "index,status,reason,time_s";
  for (const auto& c : table.header.columns) out << ',' << c;
  out << '\n';
  out << std::setprecision(12);
  for (const auto& row : table.rows) {
    std::string reason = row.reason;
    std::replace(reason.begin(), reason.end(), '"', '\'');
    out << row.index << ',' << to_string(row.status) << ",\"" << reason << "\"," << row.time_s;
    for (double v : row.values) {
      out << ',';
      if (std::isfinite(v)) out << v;
    }
    out << '\n';
  }
  write_text_atomically(path, out.str());
}

}  // namespace softdrone
