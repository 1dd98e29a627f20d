// `usph study`: a small study completes with one finite row per run and valid PNG/SVG charts; a deliberately
// unstable setting is recorded as unstable with its diagnostic while the rest completes; an interrupted study
// resumes with only the missing runs.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Result {
  int status;
  std::string output;
};

Result run(const std::string& args) {
  const std::string cmd = "cd '" + std::string(USPH_SOURCE_DIR) + "/tests/study' && '" + USPH_EXE + "' " + args + " 2>&1";
  Result r{-1, ""};
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) r.output.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::vector<std::vector<std::string>> rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::vector<std::vector<std::string>> out;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::string cell;
    bool q = false;
    for (char c : line) {
      if (c == '"') q = !q;
      else if (c == ',' && !q) cells.push_back(cell), cell.clear();
      else cell += c;
    }
    cells.push_back(cell);
    out.push_back(cells);
  }
  return out;
}

size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("usph_study_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

std::string head(const fs::path& f, size_t n) {
  std::ifstream in(f, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), std::streamsize(n));
  s.resize(size_t(in.gcount()));
  return s;
}

}  // namespace

TEST(Study, SmallStudyWritesOneFiniteRowPerRunAndValidCharts) {
  const fs::path out = fresh_dir("small");
  const Result r = run("study small_hydrostatic.yaml --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto t = rows(out / "results.csv");
  ASSERT_EQ(t.size(), 3u) << "header plus one row per run";
  const size_t err = column(t[0], "error"), wall = column(t[0], "wall_s"), steps = column(t[0], "steps"),
               status = column(t[0], "status");
  for (size_t i = 1; i < t.size(); ++i) {
    EXPECT_EQ(t[i][status], "stable");
    EXPECT_TRUE(std::isfinite(std::stod(t[i][err]))) << t[i][err];
    EXPECT_GT(std::stod(t[i][wall]), 0.0);
    EXPECT_GT(std::stoll(t[i][steps]), 0);
  }
  EXPECT_EQ(head(out / "small_hydrostatic_pareto.png", 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const std::string svg = head(out / "small_hydrostatic_pareto.svg", 4096);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("<?xml"), std::string::npos);
  fs::remove_all(out);
}

TEST(Study, UnstableSettingIsRecordedWithItsDiagnosticAndTheStudyGoesOn) {
  const fs::path out = fresh_dir("unstable");
  const Result r = run("study unstable_cfl.yaml --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto t = rows(out / "results.csv");
  ASSERT_EQ(t.size(), 3u);
  const size_t status = column(t[0], "status"), diag = column(t[0], "diagnostic"), cfl = column(t[0], "cfl");
  for (size_t i = 1; i < t.size(); ++i) {
    if (t[i][cfl] == "4.0") {
      EXPECT_EQ(t[i][status], "unstable");
      EXPECT_NE(t[i][diag].find("simulation stopped at t = "), std::string::npos) << t[i][diag];
      // It blows up step after step: most of its recent attempts are rejected before dt reaches min_dt.
      EXPECT_NE(t[i][diag].find("of the last 64 attempted steps were rejected"), std::string::npos) << t[i][diag];
    } else {
      EXPECT_EQ(t[i][status], "stable") << t[i][diag];
      EXPECT_TRUE(t[i][diag].empty());
    }
  }
  fs::remove_all(out);
}

TEST(Study, InterruptedStudyResumesWithOnlyTheMissingRuns) {
  const fs::path out = fresh_dir("resume");
  const Result first = run("study small_hydrostatic.yaml --no-charts --max-runs 1 --out '" + out.string() + "'");
  ASSERT_EQ(first.status, 0) << first.output;
  ASSERT_EQ(rows(out / "results.csv").size(), 2u) << "one finished run";
  const std::string first_row = rows(out / "results.csv")[1][0];
  const Result second = run("study small_hydrostatic.yaml --no-charts --out '" + out.string() + "'");
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_NE(second.output.find("1 finished earlier"), std::string::npos) << second.output;
  EXPECT_EQ(second.output.find("[1/2]"), std::string::npos) << "the finished run was run again:\n" << second.output;
  EXPECT_NE(second.output.find("[2/2]"), std::string::npos) << second.output;
  const auto t = rows(out / "results.csv");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[1][0], first_row) << "the earlier result was kept as it was";
  fs::remove_all(out);
}

// measure finer_run: the reference run at reference_spacing is computed once (kept across a resume), and the
// coarser run's error against it is the larger one.
TEST(Study, FinerRunReferenceIsComputedOnceAndTheFinerSettingIsCloser) {
  const fs::path out = fresh_dir("finer");
  const Result first = run("study small_finer_run.yaml --no-charts --max-runs 1 --out '" + out.string() + "'");
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_NE(first.output.find("study: reference run at particle_spacing 0.05 m"), std::string::npos) << first.output;
  const auto ref = rows(out / "reference_run.csv");
  ASSERT_EQ(ref.size(), 2u + 7u) << "tag, header, t = 0 and 6 samples";
  EXPECT_EQ(ref[0][0], "# finer_run reference: particle_spacing=0.05");
  EXPECT_DOUBLE_EQ(std::stod(ref[8][0]), 0.3);
  const Result second = run("study small_finer_run.yaml --no-charts --out '" + out.string() + "'");
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_NE(second.output.find("study: reference run from "), std::string::npos) << second.output;
  EXPECT_EQ(second.output.find("study: reference run at"), std::string::npos) << "reference recomputed:\n" << second.output;
  const auto t = rows(out / "results.csv");
  ASSERT_EQ(t.size(), 3u);
  const size_t err = column(t[0], "error"), spacing = column(t[0], "particle_spacing");
  ASSERT_EQ(t[1][spacing], "0.2");
  ASSERT_EQ(t[2][spacing], "0.1");
  const double coarse = std::stod(t[1][err]), finer = std::stod(t[2][err]);
  EXPECT_GT(finer, 0.0);
  EXPECT_LT(finer, coarse) << "the run nearer the reference resolution should be nearer the reference";
  fs::remove_all(out);
}

TEST(Study, FinerRunWithoutReferenceSpacingNamesTheLineAndTheKey) {
  const fs::path dir = fresh_dir("finer_bad");
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "study:\n  scene: x.yaml\n  measure: finer_run\ngrid:\n  particle_spacing: [0.1]\n";
  const Result r = run("study '" + (dir / "bad.yaml").string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:2:3: error: measure finer_run needs 'reference_spacing' (m), the spacing of the "
                          "reference run"),
            std::string::npos)
      << r.output;
  fs::remove_all(dir);
}

TEST(Study, FinerRunQuantityAlongZInA2DSceneNamesTheStudyAndTheScene) {
  const fs::path dir = fresh_dir("finer_z");
  fs::create_directories(dir);
  const std::string scene = std::string(USPH_SOURCE_DIR) + "/examples/scenes/dambreak2d.yaml";
  std::ofstream(dir / "z.yaml") << "study:\n  scene: " << scene
                                << "\n  measure: finer_run\n  reference_spacing: 0.1\n  quantity: max_z\n  end: 0.01\n"
                                   "grid:\n  particle_spacing: [0.2]\n";
  const Result r = run("study '" + (dir / "z.yaml").string() + "' --out '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("z.yaml: error: quantity 'max_z' needs a 3D scene, and " + scene + " has dimensions: 2"),
            std::string::npos)
      << r.output;
  fs::remove_all(dir);
}

TEST(Study, FinerRunReferenceNotFinerThanTheSceneIsAnError) {
  const fs::path dir = fresh_dir("finer_coarse");
  fs::create_directories(dir);
  const std::string scene = std::string(USPH_SOURCE_DIR) + "/examples/scenes/dambreak2d.yaml";
  std::ofstream(dir / "c.yaml") << "study:\n  scene: " << scene
                                << "\n  measure: finer_run\n  reference_spacing: 0.05\n  end: 0.01\n"
                                   "grid:\n  cfl: [0.25]\n";
  const Result r = run("study '" + (dir / "c.yaml").string() + "' --out '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("c.yaml: error: reference_spacing 0.05 is not finer than the particle_spacing 0.02 of " + scene + ": the reference must be the finer run"),
            std::string::npos)
      << r.output;
  fs::remove_all(dir);
}

// martin_moyce_front fits a release delay per run by default (the run at T - dT against the experiment at T) and
// writes it to results.csv; a fixed delay of 0 is the unshifted comparison, which the fit can only improve on.
TEST(Study, MartinMoyceFrontFitsAReleaseDelayAndRecordsIt) {
  auto study_with = [](const std::string& delay) {
    const fs::path out = fresh_dir("delay_" + delay);
    const fs::path file = fs::path(USPH_SOURCE_DIR) / "tests" / "study" / ("delay_" + delay + ".yaml");
    std::ifstream in(fs::path(USPH_SOURCE_DIR) / "tests" / "study" / "dambreak_release_delay.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    text.replace(text.rfind("DELAY"), 5, delay);
    std::ofstream(file) << text;
    const Result r = run("study '" + file.string() + "' --out '" + out.string() + "' --no-charts");
    fs::remove(file);
    EXPECT_EQ(r.status, 0) << r.output;
    const auto t = rows(out / "results.csv");
    EXPECT_EQ(t.size(), 2u);
    return std::make_pair(std::stod(t[1][column(t[0], "error")]), t[1][column(t[0], "release_delay")]);
  };
  const auto [fitted_error, fitted] = study_with("fit");
  const auto [raw_error, none] = study_with("0");
  EXPECT_EQ(none, "0.0000");
  const double dT = std::stod(fitted);
  EXPECT_GT(dT, 0.0);
  EXPECT_LT(dT, 0.3);
  EXPECT_LT(fitted_error, raw_error) << "dT = " << dT;
}

TEST(Study, ReleaseDelayThatIsNotANumberNamesTheLine) {
  const fs::path file = fs::temp_directory_path() / ("usph_bad_delay_" + std::to_string(::getpid()) + ".yaml");
  std::ifstream in(fs::path(USPH_SOURCE_DIR) / "tests" / "study" / "dambreak_release_delay.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text.replace(text.rfind("DELAY"), 5, "soon");
  text.replace(text.find("../../examples"), 14, std::string(USPH_SOURCE_DIR) + "/examples");
  std::ofstream(file) << text;
  const Result r = run("study '" + file.string() + "' --no-charts");
  fs::remove(file);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(file.string() + ":9:18: error: 'release_delay' must be fit or a delay in T in [0, 1], got 'soon'"),
            std::string::npos)
      << r.output;
}

// plate_period: the period error of each run against plate theory, as the elastic validation measures it (at 4
// particles across: about 7.5 % with support 1.5 d and 20 % with 2 d), so the smaller support is the better run.
TEST(Study, PlatePeriodMeasuresThePeriodErrorAgainstPlateTheory) {
  const fs::path out = fresh_dir("plate");
  const Result r = run("study small_plate_period.yaml --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto t = rows(out / "results.csv");
  ASSERT_EQ(t.size(), 3u) << "header plus one row per run";
  const size_t err = column(t[0], "error"), support = column(t[0], "support_factor");
  double e15 = NAN, e20 = NAN;
  for (size_t i = 1; i < t.size(); ++i) (t[i][support] == "1.5" ? e15 : e20) = std::stod(t[i][err]);
  std::printf("plate_period at d = 0.005: error %.4f (support 1.5 d), %.4f (2 d)\n", e15, e20);
  EXPECT_GT(e15, 0.03);
  EXPECT_LT(e15, 0.12);
  EXPECT_GT(e20, e15);
  fs::remove_all(out);
}

TEST(Study, PlatePeriodWithoutAProbeNamesTheMissingKey) {
  const fs::path dir = fresh_dir("plate_bad");
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "study:\n  scene: x.yaml\n  measure: plate_period\n  plate_length: 0.2\n"
                                     "  plate_thickness: 0.02\ngrid:\n  particle_spacing: [0.1]\n";
  const Result r = run("study '" + (dir / "bad.yaml").string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:2:3: error: measure plate_period needs 'plate_length' and 'plate_thickness' (m) "
                          "and 'probe' ([x, y] or [x, y, z] in m, the particle whose y is followed), missing 'probe'"),
            std::string::npos)
      << r.output;
  fs::remove_all(dir);
}

// granular_runout: the normalised runout of the sand column against a reference, as test_sand measures it (3.317
// at 25 particles across H0 with sand 1.2.0, so |3.317 - 3| / 3 = 0.106).
TEST(Study, GranularRunoutMeasuresTheRunoutAgainstItsReference) {
  const fs::path out = fresh_dir("runout");
  const Result r = run("study small_granular_runout.yaml --no-charts --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto t = rows(out / "results.csv");
  ASSERT_EQ(t.size(), 2u) << "header plus one run";
  const double e = std::stod(t[1][column(t[0], "error")]);
  std::printf("granular_runout at d = 0.008: error %.4f (runout %.3f or %.3f)\n", e, 3.0 * (1 - e), 3.0 * (1 + e));
  EXPECT_EQ(t[1][column(t[0], "status")], "stable");
  EXPECT_NEAR(e, std::abs(3.317 - 3.0) / 3.0, 0.01);
  fs::remove_all(out);
}

TEST(Study, GranularRunoutWithoutAColumnWidthNamesTheMissingKey) {
  const fs::path dir = fresh_dir("runout_bad");
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "study:\n  scene: x.yaml\n  measure: granular_runout\n  runout_set: column\n"
                                     "  runout_reference: 3.0\ngrid:\n  particle_spacing: [0.1]\n";
  const Result r = run("study '" + (dir / "bad.yaml").string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:2:3: error: measure granular_runout needs 'runout_set' (the sand set), "
                          "'column_width' (m, the column standing on x in [0, column_width]) and 'runout_reference' "
                          "(the normalised runout the error is taken against), missing 'column_width'"),
            std::string::npos)
      << r.output;
  fs::remove_all(dir);
}
