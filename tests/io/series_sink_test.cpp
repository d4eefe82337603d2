// The time series sink (io/series_sink.hpp): CSV text with each number's digits, and the same rows as a NumPy
// .npy file (format 1.0: magic, version, a header dict padded to 64 bytes, little-endian float64 rows).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "test_util.hpp"
#include "wheelset/io/series_sink.hpp"

namespace wheelset::io {
namespace {

TEST(SeriesSink, WritesTheCsvAndTheSameRowsAsNpy) {
  SeriesSink s(true);
  s.header("t [s],y [m],it's [-],n [-]\n");
  for (int i = 0; i < 3; ++i) {
    s.number(0.002 * i, 9);
    s.number(1.0 / 3.0 + i, 4);
    s.empty();
    s.integer(i);
    s.end_row();
  }
  EXPECT_EQ(s.csv(), "t [s],y [m],it's [-],n [-]\n0,0.3333,,0\n0.002,1.333,,1\n0.004,2.333,,2\n");
  const std::string f = s.npy();
  ASSERT_GT(f.size(), 10u);
  EXPECT_EQ(f.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  std::uint16_t len = 0;
  std::memcpy(&len, f.data() + 8, 2);
  EXPECT_EQ((10 + len) % 64, 0);
  const std::string dict = f.substr(10, len);
  EXPECT_EQ(dict.back(), '\n');
  EXPECT_NE(dict.find("{'descr': [('t [s]', '<f8'), ('y [m]', '<f8'), ('it\\'s [-]', '<f8'), ('n [-]', '<f8'), ]"),
            std::string::npos) << dict;
  // (the count padded to 20 characters: a streamed file's header is rewritten in place at the end)
  EXPECT_NE(dict.find("'fortran_order': False, 'shape': (3                   ,), }"), std::string::npos) << dict;
  ASSERT_EQ(f.size(), 10u + len + 3 * 4 * sizeof(double));
  double v[12];
  std::memcpy(v, f.data() + 10 + len, sizeof v);
  EXPECT_EQ(v[4], 0.002);
  EXPECT_EQ(v[5], 1.0 / 3.0 + 1);  // exact, where the CSV has 4 digits
  EXPECT_TRUE(std::isnan(v[6]));
  EXPECT_EQ(v[11], 2.0);
  EXPECT_TRUE(SeriesSink(false).npy().empty());
}

// Streamed to files (a long run, issue 16), the sink writes the same bytes as it holds in memory, across its
// spills of SeriesSink::kHeld bytes, and holds no more than that after a row.
TEST(SeriesSink, StreamedFilesHoldTheSameBytesAsTheSinkInMemory) {
  const auto dir = test::temp_dir("series_stream");
  SeriesSink held(true), streamed(true);
  core::AtomicFile csv(dir / "t.csv"), npy(dir / "t.npy");
  streamed.stream_to(&csv, &npy);
  for (SeriesSink* s : {&held, &streamed}) {
    s->header("t [s],y [m],n [-]\n");
    for (int i = 0; i < 100000; ++i) {  // 2.2 MB of CSV, 2.4 MB of doubles: several spills
      s->number(1e-3 * i, 9);
      s->number(std::sin(1e-3 * i) / 3, 10);
      s->integer(i % 7);
      s->end_row();
      if (s == &streamed) {
        ASSERT_LE(s->csv().size(), SeriesSink::kHeld) << "row " << i;
      }
    }
    s->finish();
  }
  csv.commit();
  npy.commit();
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(slurp(dir / "t.csv"), held.csv());
  EXPECT_EQ(slurp(dir / "t.npy"), held.npy());
  EXPECT_GT(held.csv().size(), 2u << 20);
}

#ifdef WHEELSET_CLI
// The file a run writes with --npy loads in NumPy with the CSV's columns and values (/usr/bin/python3 with numpy,
// a dependency of the study's figures).
TEST(CliNpy, ARunsNpyLoadsInNumpyAsItsCsv) {
  const auto dir = test::temp_dir("series_npy");
  const test::CliResult r = test::run_cli("run '" WHEELSET_SOURCE_DIR "/cases/haque1996/cg_load.toml' --set "
                                          "simulation.end_time=0.5 --npy --out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string script =
      "import csv, math, numpy, sys; d = sys.argv[1]; a = numpy.load(d + '/timeseries.npy'); "
      "rows = list(csv.reader(open(d + '/timeseries.csv'))); "
      "assert list(a.dtype.names) == rows[0], 'columns'; assert len(a) == len(rows) - 1, 'rows'; "
      "bad = [(i, n) for i, row in enumerate(rows[1:]) for n, v in zip(rows[0], row) "
      "if not math.isclose(float(v), a[n][i], rel_tol=1e-5, abs_tol=1e-300)]; "
      "assert not bad, bad[:3]";
  const int status = std::system(("/usr/bin/python3 -c \"" + script + "\" '" + dir.string() + "'").c_str());
  EXPECT_EQ(status, 0);
  std::filesystem::remove_all(dir);
}
#endif

}  // namespace
}  // namespace wheelset::io
