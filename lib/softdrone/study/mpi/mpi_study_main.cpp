// softdrone_mpi_study: spreads one study over MPI ranks (built with -DSOFTDRONE_WITH_MPI=ON).
//   mpirun -n R softdrone_mpi_study STUDY.json --out FILE.h5 [--threads T] [--json]
//   softdrone_mpi_study --compare A.h5 B.h5      (exit 0 iff both hold the same results)
// Rank r runs shard r/R into FILE.h5.rank<r>of<R>.h5 (resumable like any shard), then rank 0
// merges the parts into FILE.h5 and removes them. A small executable over the static
// libraries of the normal build: MPI never enters the library itself.
#include <mpi.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/study/study_runner.hpp"
#include "softdrone/study/study_spec.hpp"
#include "softdrone/study/study_table.hpp"

namespace {
using namespace softdrone;

int compare(const std::string& a, const std::string& b) {
  const StudyTable x = read_study_table(a), y = read_study_table(b);
  if (x.header.fingerprint != y.header.fingerprint || x.rows.size() != y.rows.size()) {
    std::cerr << "different studies or row counts: " << x.rows.size() << " vs " << y.rows.size()
              << "\n";
    return 1;
  }
  for (std::size_t i = 0; i < x.rows.size(); ++i) {
    if (!same_result(x.rows[i], y.rows[i])) {
      std::cerr << "row " << i << " (sample " << x.rows[i].index << ") differs\n";
      return 1;
    }
  }
  std::cout << "same results: " << x.rows.size() << " rows\n";
  return 0;
}

int run(int argc, char** argv, int rank, int size) {
  std::string study, out;
  int threads = 1;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--compare" && i + 2 < argc)
      return rank == 0 ? compare(argv[i + 1], argv[i + 2]) : 0;
    if (arg == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (arg == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (arg == "--json") {
      json = true;
    } else if (study.empty() && arg.rfind("--", 0) != 0) {
      study = arg;
    } else {
      throw InputError(
          "", arg, "usage: softdrone_mpi_study STUDY.json --out FILE.h5 [--threads T] [--json]");
    }
  }
  if (study.empty() || out.empty()) {
    throw InputError("", "",
                     "usage: softdrone_mpi_study STUDY.json --out FILE.h5 [--threads T] [--json]");
  }
  const StudySpec spec = load_study(study);
  StudyRunOptions options;
  options.shard = {rank, size};
  options.threads = threads;
  options.progress = rank == 0;
  const std::string part =
      out + ".rank" + std::to_string(rank) + "of" + std::to_string(size) + ".h5";
  const StudyRunSummary s = run_study(spec, part, options);
  int complete = s.complete ? 1 : 0, all_complete = 0;
  MPI_Allreduce(&complete, &all_complete, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (!all_complete) {
    if (rank == 0) std::cerr << "softdrone_mpi_study: a rank did not complete its shard\n";
    return 1;
  }
  if (rank == 0) {
    std::vector<std::filesystem::path> parts;
    for (int r = 0; r < size; ++r)
      parts.emplace_back(out + ".rank" + std::to_string(r) + "of" + std::to_string(size) + ".h5");
    const StudyTable merged = merge_study_tables(parts);
    write_study_table(out, merged);
    for (const auto& p : parts) std::filesystem::remove(p);
    if (json) {
      std::cout << nlohmann::json{{"status", merged.header.complete ? "complete" : "incomplete"},
                                  {"table", out},
                                  {"ranks", size},
                                  {"rows", merged.rows.size()}}
                       .dump(2)
                << std::endl;
    } else {
      std::cout << spec.name << ": " << merged.rows.size() << " rows from " << size << " ranks -> "
                << out << "\n";
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int code = 0;
  try {
    code = run(argc, argv, rank, size);
  } catch (const InputError& e) {
    if (rank == 0) std::cerr << "softdrone_mpi_study: error: " << e.what() << std::endl;
    code = 2;
  } catch (const std::exception& e) {
    std::cerr << "softdrone_mpi_study (rank " << rank << "): computation failed: " << e.what()
              << std::endl;
    code = 1;
  }
  MPI_Finalize();
  return code;
}
