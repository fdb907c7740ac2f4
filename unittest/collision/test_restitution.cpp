// Unit tests of the restitution laws and the impact Stokes number (seed paper Eqs. 2-4), no LAMMPS.

#include "restitution.h"

#include "laws/law_style.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

using namespace WETLB::Collision;

namespace {
constexpr double kPi = 3.14159265358979323846;

// a FileReader over files held in memory
struct MemoryFiles {
  std::map<std::string, std::string> files;
  std::vector<std::string> reads;    // paths asked for, in order
  FileReader reader()
  {
    return [this](const std::string &path, std::string &text) -> std::string {
      reads.push_back(path);
      const auto found = files.find(path);
      if (found == files.end()) return "cannot open it: No such file or directory";
      text = found->second;
      return "";
    };
  }
};

// "table NAME" through the registry with the file's text; the law, or the parse/make error
struct TableResult {
  RestitutionLaw law;
  std::string error;
};
TableResult table_from_text(const std::string &text)
{
  MemoryFiles fs;
  fs.files["e.table"] = text;
  TableResult out;
  const ParsedLaw parsed = parse_law({"table", "e.table"}, fs.reader());
  out.error = parsed.error;
  if (out.error.empty()) out.error = make_law(parsed.spec, LawContext(), out.law);
  return out;
}

// Eq. 2 sampled at St_i = St_c q^i, i = 0..n (what the lmp case wall_rebound_table writes), with
// a '#' header, a comment after a row and a blank line
std::string equation2_table(double stc, double q, int n)
{
  std::string text = "# St  e/e_dry: Eq. 2 with St_c = " + std::to_string(stc) + "\n\n";
  char line[80];
  for (int i = 0; i <= n; i++) {
    const double st = stc * std::pow(q, i);
    std::snprintf(line, sizeof(line), "%.17g %.17g%s\n", st, 1.0 - stc / st,
                  i == 0 ? "   # onset of rebound" : "");
    text += line;
  }
  return text;
}
}    // namespace

TEST(WetRestitution, IsZeroBelowCriticalStokes)
{
  const auto law = RestitutionLaw::linear(10.0);
  EXPECT_EQ(law(0.97, 0.0), 0.0);
  EXPECT_EQ(law(0.97, 5.0), 0.0);
  EXPECT_EQ(law(0.97, 10.0), 0.0) << "St = St_c is the onset of rebound: e = 0";
  EXPECT_GT(law(0.97, 10.0 * (1.0 + 1e-12)), 0.0);
}

TEST(WetRestitution, LinearLawMatchesEquation2)
{
  const auto law = RestitutionLaw::linear(10.0);
  for (double st : {10.5, 20.0, 100.0, 1e3, 1e6})
    EXPECT_NEAR(law(0.97, st), 0.97 * (1.0 - 10.0 / st), 1e-15) << "St = " << st;
  EXPECT_NEAR(law(0.97, 1e12), 0.97, 1e-10) << "dry limit at large St";
}

TEST(WetRestitution, ExponentialLawOfLegendre)
{
  const auto law = RestitutionLaw::exponential();
  EXPECT_EQ(law.coefficients(), std::vector<double>{35.0});
  EXPECT_EQ(law.describe(), "exponential (k = 35)");
  EXPECT_NEAR(law(0.9, 35.0), 0.9 * std::exp(-1.0), 1e-15);
  EXPECT_EQ(law(0.9, 0.0), 0.0);
  EXPECT_LT(law(0.9, 1.0), 1e-15);
}

TEST(WetRestitution, DryLawIgnoresStokes)
{
  const auto law = RestitutionLaw::dry();
  EXPECT_EQ(law(0.8, 0.0), 0.8);
  EXPECT_EQ(law(0.8, 1e-3), 0.8);
  EXPECT_EQ(law(0.8, 1e9), 0.8);
}

TEST(WetRestitution, MonotoneInStokes)
{
  for (const auto &law : {RestitutionLaw::linear(10.0), RestitutionLaw::exponential(35.0)}) {
    double prev = 0.0;
    for (double st = 0.1; st < 1e5; st *= 1.3) {
      const double e = law(0.97, st);
      EXPECT_GE(e, prev) << law.name() << " St = " << st;
      EXPECT_LE(e, 0.97);
      prev = e;
    }
  }
}

TEST(StokesNumber, Equation3EqualsEquation4ForSpheres)
{
  // two spheres of different size and density; Re built on particle 1 and velocity scale U
  const double mu = 0.05748, rho_f = 1208.0;    // 80 % glycerine (Table 1)
  const double r1 = 0.635e-2, r2 = 1.27e-2, rho1 = 7830.0, rho2 = 1208.0;
  const double m1 = 4.0 / 3.0 * kPi * r1 * r1 * r1 * rho1;
  const double m2 = 4.0 / 3.0 * kPi * r2 * r2 * r2 * rho2;
  const double u_scale = 0.37, un = 0.8;
  const double st3 = stokes_number(reduced(m1, m2), un * u_scale, reduced(r1, r2), mu);
  const double re = rho_f * u_scale * 2.0 * r1 / mu;
  const double st4 = stokes_number_dimensionless(re, un, rho1 / rho_f, r1 / r2, m1 / m2);
  EXPECT_NEAR(st3 / st4, 1.0, 1e-13);
}

TEST(StokesNumber, WallLimitReproducesTable1)
{
  // Table 1 of the seed paper: St = Re (rho_p/rho)/9 for the settling sphere against a wall
  // (Eq. 4 with U_n = 1 and the radius and mass ratios zero); reference values ../shared/reference/
  struct Row {
    double rho_p, re, st;
  };
  const Row rows[] = {{1410.0, 31.4648, 4.0811},
                      {2160.0, 91.7935, 18.2388},
                      {7830.0, 311.1846, 224.1352},
                      {8530.0, 330.5544, 259.3714}};
  const double mu = 0.05748, rho_f = 1208.0, d = 1.27e-2;
  for (const Row &row : rows) {
    const double st4 = stokes_number_dimensionless(row.re, 1.0, row.rho_p / rho_f, 0.0, 0.0);
    EXPECT_NEAR(st4 / row.st, 1.0, 1e-4) << "rho_p = " << row.rho_p;
    // the same through Eq. 3 with the terminal velocity U = Re mu/(rho d), m* = m, R* = R
    const double u = row.re * mu / (rho_f * d);
    const double m = kPi / 6.0 * d * d * d * row.rho_p;
    const double st3 = stokes_number(reduced(m, INFINITY), u, reduced(d / 2, INFINITY), mu);
    EXPECT_NEAR(st3 / row.st, 1.0, 1e-4) << "rho_p = " << row.rho_p;
  }
}

TEST(StokesNumber, ReducedIsExactForAWall)
{
  EXPECT_EQ(reduced(3.0, INFINITY), 3.0);
  EXPECT_NEAR(reduced(2.0, 2.0), 1.0, 1e-16);
}

// ---- the registry and the sub-model interface ----

TEST(RestitutionLaws, RegistryKnowsEveryLawAndListsItsSyntax)
{
  for (const char *name : {"linear", "exponential", "dry", "table"}) EXPECT_TRUE(is_law(name));
  EXPECT_FALSE(is_law("hertz"));
  EXPECT_EQ(law_usage(), "linear, exponential [k], dry or table FILE");
  const ParsedLaw bad = parse_law({"hertz", "1.0"});
  EXPECT_EQ(bad.error,
            "restitution must be linear, exponential [k], dry or table FILE (got hertz)");
}

TEST(RestitutionLaws, EachLawTakesOnlyItsOwnWords)
{
  const ParsedLaw lin = parse_law({"linear", "gap", "0.001"});
  EXPECT_EQ(lin.error, "");
  EXPECT_EQ(lin.used, 1);
  const ParsedLaw exp_k = parse_law({"exponential", "20", "gap", "0.001"});
  EXPECT_EQ(exp_k.used, 2);
  EXPECT_EQ(exp_k.spec.coeffs, std::vector<double>{20.0});
  const ParsedLaw exp_default = parse_law({"exponential", "gap", "0.001"});
  EXPECT_EQ(exp_default.used, 1);
  ASSERT_EQ(exp_default.spec.coeffs.size(), 1u);
  EXPECT_TRUE(std::isnan(exp_default.spec.coeffs[0])) << "k left to the default";
  EXPECT_EQ(parse_law({"exponential", "-3"}).error,
            "exponential restitution k must be > 0 (got -3)");
  MemoryFiles fs;
  fs.files["a.table"] = "1 0\n10 1\n";
  const ParsedLaw tab = parse_law({"table", "a.table", "iterations", "5"}, fs.reader());
  EXPECT_EQ(tab.error, "");
  EXPECT_EQ(tab.used, 2);
  EXPECT_EQ(fs.reads, std::vector<std::string>{"a.table"}) << "the file is read once";
  EXPECT_EQ(tab.spec.coeffs, (std::vector<double>{1.0, 0.0, 10.0, 1.0}));
  EXPECT_EQ(parse_law({"table"}).error,
            "restitution table needs a file name: restitution table FILE");
}

TEST(RestitutionLaws, LinearTakesTheCriticalStokesNumberFromTheStyle)
{
  RestitutionLaw law;
  LawContext context;
  EXPECT_NE(make_law({"linear", {}}, context, law).find("critical Stokes number is not set"),
            std::string::npos);
  context.critical_stokes = 10.0;
  ASSERT_EQ(make_law({"linear", {}}, context, law), "");
  EXPECT_EQ(law.describe(), "linear (St_c = 10)");
  EXPECT_EQ(law(0.97, 20.0), RestitutionLaw::linear(10.0)(0.97, 20.0));
}

TEST(RestitutionLaws, MergeTakesTheFallbackLawOrItsDefaultsOfTheSameLaw)
{
  const LawSpec pair_exp{"exponential", {20.0}}, wall_exp{"exponential", {kUnsetCoefficient}};
  EXPECT_EQ(merge_law(LawSpec(), pair_exp).coeffs, std::vector<double>{20.0})
      << "no law: the pair's";
  EXPECT_EQ(merge_law(wall_exp, pair_exp).coeffs, std::vector<double>{20.0})
      << "k not given: the pair's";
  const LawSpec wall_dry{"dry", {}};
  EXPECT_EQ(merge_law(wall_dry, pair_exp).name, "dry");
  RestitutionLaw law;
  ASSERT_EQ(make_law(merge_law(wall_exp, LawSpec{"linear", {}}), LawContext(), law), "");
  EXPECT_EQ(law.coefficients(), std::vector<double>{RestitutionLaw::kLegendreExponent});
}

// Every registered law, whatever it is, rebuilds from its coefficients (what a restart file keeps)
// into a law equal at every Stokes number, and describes itself under its own name.
TEST(RestitutionLaws, EveryLawRoundTripsThroughItsCoefficients)
{
  MemoryFiles fs;
  fs.files["eq2.table"] = equation2_table(10.0, std::pow(10.0, 0.05), 80);
  const std::vector<std::vector<std::string>> inputs = {
      {"linear"}, {"exponential"}, {"exponential", "12.5"}, {"dry"}, {"table", "eq2.table"}};
  LawContext context;
  context.critical_stokes = 10.0;
  for (const auto &words : inputs) {
    const ParsedLaw parsed = parse_law(words, fs.reader());
    ASSERT_EQ(parsed.error, "") << words[0];
    RestitutionLaw law, again;
    ASSERT_EQ(make_law(parsed.spec, context, law), "") << words[0];
    ASSERT_EQ(make_law(LawSpec{law.name(), law.coefficients()}, context, again), "") << words[0];
    EXPECT_EQ(law.name(), words[0]);
    EXPECT_EQ(law.describe().rfind(words[0], 0), 0u) << law.describe();
    EXPECT_EQ(again.describe(), law.describe());
    for (double st = 1e-3; st < 1e7; st *= 1.07) EXPECT_EQ(again(0.9, st), law(0.9, st)) << st;
  }
}

TEST(RestitutionLaws, CopiesShareOneLaw)
{
  const RestitutionLaw a = RestitutionLaw::exponential(20.0);
  const RestitutionLaw b = a;    // what every SolverContact does
  EXPECT_EQ(a(0.9, 30.0), b(0.9, 30.0));
  const RestitutionLaw d1 = RestitutionLaw::dry(), d2 = RestitutionLaw::dry();
  EXPECT_EQ(d1.describe(), "dry");
  EXPECT_EQ(d2(0.5, 1.0), 0.5);
}

// ---- the table law ----

// Eq. 2 sampled at St_c q^i with q = 10^(1/20) (20 rows a decade): interpolated linearly in log St,
// exact at the rows, and between rows i and i+1 within e_dry (ln q)^2/8 St_c/St_i of Eq. 2, a bound
// the error approaches (it is not loose by more than a few per cent near St_c).
TEST(WetRestitution, TableSampledFromEquation2ReproducesIt)
{
  const double stc = 10.0, q = std::pow(10.0, 0.05), e_dry = 0.97;
  const int n = 80;    // St 10 to 1e5
  const auto table = table_from_text(equation2_table(stc, q, n));
  ASSERT_EQ(table.error, "");
  const RestitutionLaw eq2 = RestitutionLaw::linear(stc);
  const double lnq = std::log(q);
  double worst_ratio = 0.0;
  for (int i = 0; i < n; i++) {
    const double st_i = stc * std::pow(q, i);
    EXPECT_EQ(table.law(e_dry, st_i), e_dry * (1.0 - stc / st_i)) << "row " << i;
    const double bound = e_dry * lnq * lnq / 8.0 * stc / st_i;
    for (int k = 1; k < 50; k++) {
      const double st = st_i * std::pow(q, k / 50.0);
      const double err = std::fabs(table.law(e_dry, st) - eq2(e_dry, st));
      ASSERT_LE(err, bound * (1.0 + 1e-9)) << "St = " << st;
      worst_ratio = std::max(worst_ratio, err / bound);
    }
  }
  EXPECT_GT(worst_ratio, 0.9) << "the stated error bound is nearly reached: it is the right one";
  // below the first row and above the last: constant
  EXPECT_EQ(table.law(e_dry, 5.0), 0.0);
  EXPECT_EQ(table.law(e_dry, 1e-9), 0.0);
  EXPECT_EQ(table.law(e_dry, 0.0), 0.0);
  const double last = 1.0 - stc / (stc * std::pow(q, n));
  EXPECT_EQ(table.law(e_dry, 1e9), e_dry * last);
  // about half the error of linear interpolation in St at the same rows
  const double bound_st = (q - 1.0) * (q - 1.0) / 4.0, bound_log = lnq * lnq / 8.0;
  EXPECT_NEAR(bound_st / bound_log, 2.0, 0.3);
}

TEST(WetRestitution, TableIsExactAtEveryRowAndConstantBeyond)
{
  const auto table = table_from_text("0.5 0.25\n2 0.75\n8 0.5\n");
  ASSERT_EQ(table.error, "");
  EXPECT_EQ(table.law(0.8, 0.5), 0.8 * 0.25);
  EXPECT_EQ(table.law(0.8, 2.0), 0.8 * 0.75);
  EXPECT_EQ(table.law(0.8, 8.0), 0.8 * 0.5);
  EXPECT_EQ(table.law(0.8, 0.1), 0.8 * 0.25);
  EXPECT_EQ(table.law(0.8, 100.0), 0.8 * 0.5);
  // midway in log St: sqrt(0.5 * 2) = 1, sqrt(2 * 8) = 4
  EXPECT_NEAR(table.law(1.0, 1.0), 0.5, 1e-15);
  EXPECT_NEAR(table.law(1.0, 4.0), 0.625, 1e-15);
  EXPECT_EQ(table.law.describe(),
            "table (3 rows, St 0.5 to 8, e/e_dry 0.25 to 0.5; linear in log St, constant beyond)");
}

TEST(WetRestitution, TableChecksEveryRow)
{
  struct Case {
    const char *text, *error;
  };
  const Case cases[] = {
      {"1 0.1\n3 0.5\n2 0.7\n",
       "restitution table e.table, line 3: St must increase strictly (got 2 after 3 on line 2)"},
      {"1 0.1\n# same St\n\n1 0.5\n",
       "restitution table e.table, line 4: St must increase strictly (got 1 after 1 on line 1)"},
      {"1 0.1\n2 1.5\n",
       "restitution table e.table, line 2: e/e_dry must be between 0 and 1 (got 1.5)"},
      {"1 -0.1\n2 0.5\n",
       "restitution table e.table, line 1: e/e_dry must be between 0 and 1 (got -0.1)"},
      {"0 0.1\n2 0.5\n", "restitution table e.table, line 1: St must be > 0 (got 0)"},
      {"# one row\n1 0.5\n",
       "restitution table e.table: needs at least 2 rows of St and e/e_dry (got 1)"},
      {"", "restitution table e.table: needs at least 2 rows of St and e/e_dry (got 0)"},
      {"1 0.1\n2 abc\n", "restitution table e.table, line 2: 'abc' is not a number"},
      {"1 0.1\n2 nan\n", "restitution table e.table, line 2: 'nan' is not a number"},
      {"1 0.1\n2 0.5 3\n",
       "restitution table e.table, line 2: expected two columns, St and e/e_dry (got 3)"},
      {"1 0.1\n2\n",
       "restitution table e.table, line 2: expected two columns, St and e/e_dry (got 1)"},
  };
  for (const Case &c : cases) EXPECT_EQ(table_from_text(c.text).error, c.error) << c.text;
  // comments, blank lines, tabs and CR LF ends are fine
  EXPECT_EQ(table_from_text("# St e\r\n\r\n 1\t0.1 # first\r\n2 0.5\r\n\n").error, "");
  // a missing file names the file
  MemoryFiles none;
  EXPECT_EQ(parse_law({"table", "no.table"}, none.reader()).error,
            "restitution table no.table: cannot open it: No such file or directory");
  // the rows of a restart file are checked as well
  RestitutionLaw law;
  EXPECT_EQ(make_law({"table", {1.0, 0.1, 0.5, 0.2}}, LawContext(), law),
            "restitution table, row 2: St must increase strictly (got 0.5 after 1 in row 1)");
  EXPECT_EQ(make_law({"table", {1.0, 0.1, 2.0}}, LawContext(), law),
            "restitution table needs at least 2 rows of St and e/e_dry (got 3 numbers)");
}

TEST(WetRestitution, ReadWholeFileReadsFromDisk)
{
  const std::string path = ::testing::TempDir() + "wetlb_restitution_test.table";
  {
    FILE *fp = std::fopen(path.c_str(), "w");
    ASSERT_NE(fp, nullptr);
    std::fputs("1 0\n100 1\n", fp);
    std::fclose(fp);
  }
  const ParsedLaw parsed = parse_law({"table", path});
  ASSERT_EQ(parsed.error, "");
  RestitutionLaw law;
  ASSERT_EQ(make_law(parsed.spec, LawContext(), law), "");
  EXPECT_NEAR(law(1.0, 10.0), 0.5, 1e-15);
  std::remove(path.c_str());
  EXPECT_NE(parse_law({"table", path}).error.find("cannot open it"), std::string::npos);
}
