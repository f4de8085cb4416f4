// globe compress / globe decompress: the report keys, --bytes, --level, --reference, and the
// one-line errors for bad input (not a .gimz, a damaged header, --bytes below the header).
// GCC 12 reports a false -Wrestrict in std::string concatenation at -O3 (GCC bug 105329).
#pragma GCC diagnostic ignored "-Wrestrict"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/fixtures.h"

namespace globe {
namespace {

std::string q(const std::filesystem::path& p) {
  return "'" + p.string() + "'";
}

TEST(CompressCli, MeshToGimzAndBack) {
  const auto dir = test::temp_dir();
  const auto spot = test::data_dir() / "spot.obj";
  const auto gimz = dir / "spot.gimz";
  const test::CommandResult c =
      test::run_cli("compress " + q(spot) + " --coder spherical -n 16 --bytes 2000 -o " + q(gimz) +
                    " --samples 20000 --json --quiet");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto j = nlohmann::json::parse(c.out);
  for (const char* key : {"bytes", "bits_per_input_vertex", "psnr_db", "rms_symmetric",
                          "seconds_encode", "seconds_decode"})
    EXPECT_TRUE(j.contains(key) && !j[key].is_null()) << key;
  EXPECT_LE(j["bytes"].get<int>(), 2000);
  EXPECT_EQ(std::filesystem::file_size(gimz), j["bytes"].get<std::uintmax_t>());
  EXPECT_GT(j["psnr_db"].get<double>(), 30.0);

  const auto ply = dir / "decoded.ply";
  const test::CommandResult d =
      test::run_cli("decompress " + q(gimz) + " -o " + q(ply) + " --level 1 --reference " +
                    q(spot) + " --samples 20000 --json --quiet");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const auto k = nlohmann::json::parse(d.out);
  EXPECT_EQ(k["n"], 8);
  EXPECT_EQ(k["remesh_vertices"], 4 * 8 * 8 + 2);  // octa n = 8: 4n² + 2 vertices
  EXPECT_LT(k["psnr_db"].get<double>(), j["psnr_db"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(ply));

  // --bytes smaller than the header, a damaged header, and a file that is not .gimz.
  const test::CommandResult small =
      test::run_cli("decompress " + q(gimz) + " -o " + q(dir / "x.ply") + " --bytes 20 --quiet");
  EXPECT_EQ(small.exit_code, 1);
  EXPECT_NE(small.err.find("smaller than the .gimz header"), std::string::npos) << small.err;
  std::string bytes;
  {
    std::ifstream in(gimz, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string cut_bytes(bytes.data(), std::min<size_t>(bytes.size(), 610));
  bytes[9] = static_cast<char>(bytes[9] ^ 0x01);
  {
    std::ofstream out(dir / "bad.gimz", std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  const test::CommandResult bad =
      test::run_cli("decompress " + q(dir / "bad.gimz") + " -o " + q(dir / "x.ply") + " --quiet");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("header is damaged"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  const test::CommandResult notg =
      test::run_cli("decompress " + q(spot) + " -o " + q(dir / "x.ply") + " --quiet");
  EXPECT_EQ(notg.exit_code, 1);
  EXPECT_NE(notg.err.find("not a .gimz file"), std::string::npos) << notg.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.ply"));

  // A truncated file decodes its intact prefix.
  {
    std::ofstream out(dir / "cut.gimz", std::ios::binary);
    out.write(cut_bytes.data(), static_cast<std::streamsize>(cut_bytes.size()));
  }
  const test::CommandResult cut = test::run_cli("decompress " + q(dir / "cut.gimz") + " -o " +
                                                q(dir / "cut.ply") + " --json --quiet");
  ASSERT_EQ(cut.exit_code, 0) << cut.err;
  EXPECT_FALSE(nlohmann::json::parse(cut.out)["top_rate"].get<bool>());
}

TEST(CompressCli, NeedsOneRateAndTheRightDomain) {
  const auto dir = test::temp_dir();
  const auto spot = test::data_dir() / "spot.obj";
  const test::CommandResult none =
      test::run_cli("compress " + q(spot) + " -o " + q(dir / "a.gimz") + " --quiet");
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.err.find("exactly one of --bytes"), std::string::npos) << none.err;
  const test::CommandResult odd =
      test::run_cli("compress " + q(spot) + " --coder spherical -n 12 --bytes 900 -o " +
                    q(dir / "a.gimz") + " --quiet");
  EXPECT_EQ(odd.exit_code, 1);
  EXPECT_NE(odd.err.find("not a power of two"), std::string::npos) << odd.err;
}

TEST(CompressCli, PsnrTarget) {
  const auto dir = test::temp_dir();
  const auto spot = test::data_dir() / "spot.obj";
  const test::CommandResult c =
      test::run_cli("compress " + q(spot) + " -n 16 --psnr 45 -o " + q(dir / "p.gimz") +
                    " --samples 20000 --json --quiet");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto j = nlohmann::json::parse(c.out);
  EXPECT_GT(j["psnr_db"].get<double>(), 44.5);
  EXPECT_GT(j["search_probes"].get<int>(), 2);
  // Smallest: a clearly smaller file does not reach the target.
  EXPECT_LT(j["bytes"].get<int>(), 20000);
}

}  // namespace
}  // namespace globe
