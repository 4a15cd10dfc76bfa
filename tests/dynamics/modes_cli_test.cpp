// softdrone modes: the lowest modes of the shipped beam scene about its equilibrium, ascending
// and converged, with one VTU per mode; a scene that does not exist is bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "softdrone/io/hdf5_file.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {

TEST(ModesCli, TheBeamsLowestModesAscendWithOneShapeFileEach) {
  const test::TempDir dir("softdrone_modes_cli");
  const std::string scene = std::string(SOFTDRONE_SOURCE_DIR) + "/tests/data/fem/beam_tendon.json";
  const test::CliResult r =
      test::run_cli("modes '" + scene + "' --count 3 --out '" + (dir / "m").string() + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["bodies"].size(), 1u);
  const nlohmann::json& b = j["bodies"][0];
  const std::vector<double> f = b["frequencies_hz"].get<std::vector<double>>();
  ASSERT_EQ(f.size(), 3u);
  EXPECT_GT(f[0], 0.0);
  EXPECT_LE(f[0], f[1]);
  EXPECT_LE(f[1], f[2]);
  EXPECT_LT(b["residual"].get<double>(), 1e-6);
  for (const auto& file : b["shape_files"])
    EXPECT_TRUE(std::filesystem::exists(file.get<std::string>()));
  const Hdf5File h5(dir / "m/modes.h5", Hdf5File::Mode::read);
  EXPECT_EQ(h5.read_matrix("bodies/0/shapes").cols(), 3);
  EXPECT_EQ(test::run_cli("modes /nonexistent.json --out '" + (dir / "x").string() + "'").exit_code,
            2);
}

}  // namespace
}  // namespace softdrone
