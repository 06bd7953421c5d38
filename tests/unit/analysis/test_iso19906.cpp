// ISO 19906 cone ice loads (Croasdale, Ralston): the worked example of iso19906.md term by term,
// the term switches, an independent Python implementation (standard library only, elliptic
// integrals by the arithmetic-geometric mean) for several cones, and input validation.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <icedem/iso19906.hpp>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#ifndef ICEDEM_PYTHON
#define ICEDEM_PYTHON "python3"
#endif
#ifndef ICEDEM_TEST_OUTPUT_DIR
#define ICEDEM_TEST_OUTPUT_DIR "."
#endif

using icedem::InputError;
using namespace icedem::iso;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double rel_diff(double a, double b) {
  const double s = std::max(std::abs(a), std::abs(b));
  return s == 0.0 ? 0.0 : std::abs(a - b) / s;
}

// The Python side, written from shared/reference/iso19906.md alone (not from the C++): reads one
// cone per line (17 numbers, the ConeIceInput fields in declaration order, angles in degrees) and
// writes "<case> <name> <value>" lines.
constexpr const char* kPythonScript = R"PY(
import math, sys

def ell_KE(k):
    """Complete elliptic integrals K(k), E(k), modulus k, by the arithmetic-geometric mean:
    K = pi / (2 AGM(1, k')), E = K (1 - sum_n 2^(n-1) c_n^2), c_0 = k, c_(n+1) = (a_n - b_n)/2."""
    a, b, c = 1.0, math.sqrt(1.0 - k * k), k
    weight, s = 0.5, 0.5 * k * k
    for _ in range(64):
        if abs(a - b) <= 1e-15 * a:  # converged; c would be rounding noise times 2^n
            break
        c = 0.5 * (a - b)
        a, b = 0.5 * (a + b), math.sqrt(a * b)
        weight *= 2.0
        s += weight * c * c
    K = math.pi / (2.0 * a)
    return K, K * (1.0 - s)

# self-check against tabulated values at k = 1/sqrt(2)
_K, _E = ell_KE(math.sqrt(0.5))
assert abs(_K - 1.8540746773013719) < 1e-13 and abs(_E - 1.3506438810476755) < 1e-13

def croasdale(h, D, DT, alpha, mu, mui, sf, E, nu, ri, rw, hr, e, theta, phi, c, g, three_d):
    a, t, p = math.radians(alpha), math.radians(theta), math.radians(phi)
    cot = lambda x: math.cos(x) / math.sin(x)
    Lc = (E * h ** 3 / (12.0 * rw * g * (1.0 - nu ** 2))) ** 0.25
    lc = D + math.pi ** 2 * Lc / 4.0 if three_d else D
    xi = (math.sin(a) + mu * math.cos(a)) / (math.cos(a) - mu * math.sin(a))
    q = 1.0 - math.tan(t) / math.tan(a)
    HB = 0.68 * xi * sf * (rw * g * h ** 5 / E) ** 0.25 * lc
    HP = D * hr ** 2 * mui * ri * g * (1 - e) * q ** 2 / (2.0 * math.tan(t))
    P = (0.5 * mui * (mui + mu) * ri * g * (1 - e) * hr ** 2 * math.sin(a) * (cot(t) - cot(a)) * q
         + 0.5 * (mui + mu) * ri * g * (1 - e) * hr ** 2 * math.cos(a) * cot(a) * q
         + hr * h * ri * g * (math.sin(a) + mu * math.cos(a)) / math.sin(a))
    HR = D * P / (math.cos(a) - mu * math.sin(a))
    HL = (0.5 * hr * ri * g * (1 - e) * ((cot(t) - cot(a)) + math.tan(p) * q) + c) * xi * D * hr * q
    HT = 1.5 * D * h ** 2 * ri * g * math.cos(a) / (math.sin(a) - mu * math.cos(a))
    H = (HB + HP + HR + HL + HT) / (1.0 - HB / (sf * lc * h))
    return dict(L_c=Lc, l_c=lc, xi=xi, H_B=HB, H_P=HP, H_R=HR, H_L=HL, H_T=HT, H=H)

def ralston(h, D, DT, alpha, mu, mui, sf, E, nu, ri, rw, hr, e, theta, phi, c, g, rho_G):
    a = math.radians(alpha)
    Y = 2.711
    G = rho_G * g * D ** 2 / (4.0 * sf * h)
    x = 1.0 + (3.0 * G + Y / 2.0) ** -0.5
    gR = (math.sin(a) + a / math.cos(a)) / ((math.pi / 2.0) * math.sin(a) ** 2
                                             + 2.0 * mu * a * math.cos(a))
    HB = (sf * h ** 2 / 3.0) * (math.tan(a) / (1.0 - mu * gR)) * (
        G * (x - 1.0) * (x + 2.0) + (1.0 + Y * x * math.log(x)) / (x - 1.0))
    W = ri * g * hr * (D ** 2 - DT ** 2) / (4.0 * math.cos(a))
    K, Ek = ell_KE(math.sin(a))
    f = math.sin(a) + mu * K * math.cos(a)
    HR = W * (math.tan(a) + mu * (Ek - f * gR * math.cos(a))) / (1.0 - mu * gR)
    return dict(G=G, x=x, g_R=gR, H_B=HB, W=W, f=f, H_R=HR, H=HB + HR, K=K, E=Ek)

cases_path, out_path = sys.argv[1], sys.argv[2]
with open(cases_path) as fin, open(out_path, "w") as fout:
    for i, line in enumerate(l for l in fin if l.strip()):
        v = [float(s) for s in line.split()]
        assert len(v) == 17, line
        rho_i, rho_w = v[9], v[10]
        out = {}
        for k, val in ralston(*v, rho_G=rho_w).items():
            out["ralston_" + k] = val
        for k, val in ralston(*v, rho_G=rho_i).items():
            out["ralston_rhoi_" + k] = val
        for k, val in croasdale(*v, three_d=True).items():
            out["croasdale_" + k] = val
        for k, val in croasdale(*v, three_d=False).items():
            out["croasdale2d_" + k] = val
        for k, val in out.items():
            fout.write("%d %s %r\n" % (i, k, val))
)PY";

std::vector<ConeIceInput> python_cases() {
  std::vector<ConeIceInput> cs;
  ConeIceInput a;  // the worked example with a neck
  a.D_T = 2.5;
  cs.push_back(a);

  ConeIceInput b;  // 45 deg, narrow, thin Bohai ice, cohesive rubble
  b.h = 0.3, b.D = 3.5, b.D_T = 1.5, b.alpha = 45, b.mu = 0.1, b.mu_i = 0.1, b.sigma_f = 0.6e6;
  b.E = 1e9, b.nu = 0.33, b.rho_i = 900, b.rho_w = 1030, b.h_r = 1.0, b.e = 0.2, b.theta = 30;
  b.phi = 40, b.c = 500;
  cs.push_back(b);

  ConeIceInput c;  // 70 deg, wide, thick ice
  c.h = 0.6, c.D = 10, c.D_T = 4, c.alpha = 70, c.mu = 0.05, c.mu_i = 0.2, c.sigma_f = 0.5e6;
  c.E = 4e9, c.nu = 0.3, c.rho_i = 910, c.rho_w = 1025, c.h_r = 2.0, c.e = 0.35, c.theta = 35;
  c.phi = 30, c.c = 0;
  cs.push_back(c);

  ConeIceInput d;  // 52 deg, no neck, high friction
  d.h = 0.2, d.D = 4, d.D_T = 0, d.alpha = 52, d.mu = 0.3, d.mu_i = 0.15, d.sigma_f = 0.55e6;
  d.E = 2e9, d.nu = 0.25, d.rho_i = 880, d.rho_w = 1030, d.h_r = 0.8, d.e = 0.4, d.theta = 20;
  d.phi = 50, d.c = 200, d.g = 9.81;
  cs.push_back(d);
  return cs;
}

std::string case_line(const ConeIceInput& i) {
  std::ostringstream o;
  o.precision(17);
  for (double v : {i.h, i.D, i.D_T, i.alpha, i.mu, i.mu_i, i.sigma_f, i.E, i.nu, i.rho_i, i.rho_w,
                   i.h_r, i.e, i.theta, i.phi, i.c, i.g})
    o << v << ' ';
  return o.str();
}

}  // namespace

TEST_CASE("Croasdale reproduces the worked example of iso19906.md", "[unit][iso19906]") {
  const ConeIceInput in;  // the defaults are the worked example
  const CroasdaleTerms t = croasdale(in);
  // Reference table of iso19906.md (IceFloe's ISO test input, every term on, 3D form).
  const std::vector<std::pair<const char*, std::pair<double, double>>> ref = {
      {"L_c", {t.L_c, 16.533}},    {"l_c", {t.l_c, 45.794}},   {"xi", {t.xi, 2.54265}},
      {"H_B", {t.H_B, 1.84412e6}}, {"H_P", {t.H_P, 2.2412e3}}, {"H_R", {t.H_R, 4.08123e5}},
      {"H_L", {t.H_L, 2.09606e5}}, {"H_T", {t.H_T, 4.2594e4}}, {"H", {t.H, 2.65970e6}}};
  for (const auto& [name, v] : ref) {
    INFO(name << ": computed " << v.first << ", reference " << v.second);
    CHECK(rel_diff(v.first, v.second) < 1e-3);  // the brief's bar: 0.1 %
    // To the printed digits (5-6 significant figures). This is what tells g = 9.80665 from
    // 9.81 (3.5e-4 in H_T) and rho_w from rho_i in L_c.
    CHECK(rel_diff(v.first, v.second) < 5e-5);
  }
  CHECK(t.V_B == Approx(t.H_B / t.xi).epsilon(1e-14));
  // The breaking ratio H_B/(sigma_f l_c h) = 0.68 xi (rho_w g h / E)^(1/4).
  const double r = 0.68 * t.xi * std::pow(in.rho_w * in.g * in.h / in.E, 0.25);
  CHECK(t.H == Approx((t.H_B + t.H_P + t.H_R + t.H_L + t.H_T) / (1.0 - r)).epsilon(1e-12));
}

TEST_CASE("Croasdale term switches", "[unit][iso19906]") {
  const ConeIceInput in;
  const CroasdaleTerms all = croasdale(in);
  const double den = 1.0 - all.H_B / (in.sigma_f * all.l_c * in.h);
  REQUIRE(den > 0.0);
  REQUIRE(den < 1.0);

  SECTION("each rubble/turning term off is 0 and leaves the sum by term / denominator") {
    struct Sw {
      const char* name;
      bool CroasdaleOptions::*flag;
      double CroasdaleTerms::*term;
    };
    const Sw sws[] = {{"pushing", &CroasdaleOptions::pushing, &CroasdaleTerms::H_P},
                      {"ride_up", &CroasdaleOptions::ride_up, &CroasdaleTerms::H_R},
                      {"lifting", &CroasdaleOptions::lifting, &CroasdaleTerms::H_L},
                      {"turning", &CroasdaleOptions::turning, &CroasdaleTerms::H_T}};
    for (const auto& s : sws) {
      INFO(s.name);
      CroasdaleOptions o;
      o.*(s.flag) = false;
      const CroasdaleTerms t = croasdale(in, o);
      CHECK(t.*(s.term) == 0.0);
      CHECK(t.H_B == all.H_B);
      CHECK(t.H == Approx(all.H - all.*(s.term) / den).epsilon(1e-12));
      CHECK(t.H < all.H);
    }
  }
  SECTION("breaking off: H_B = 0 and no denominator") {
    CroasdaleOptions o;
    o.breaking = false;
    const CroasdaleTerms t = croasdale(in, o);
    CHECK(t.H_B == 0.0);
    CHECK(t.V_B == 0.0);
    CHECK(t.H == Approx(all.H_P + all.H_R + all.H_L + all.H_T).epsilon(1e-12));
    CHECK(t.L_c == all.L_c);
    CHECK(t.xi == all.xi);
  }
  SECTION("breaking alone") {
    const CroasdaleTerms t = croasdale(in, {true, true, false, false, false, false});
    CHECK(t.H_P == 0.0);
    CHECK(t.H_R == 0.0);
    CHECK(t.H_L == 0.0);
    CHECK(t.H_T == 0.0);
    CHECK(t.H == Approx(all.H_B / den).epsilon(1e-12));
  }
  SECTION("everything off gives 0") {
    const CroasdaleTerms t = croasdale(in, {true, false, false, false, false, false});
    CHECK(t.H == 0.0);
  }
  SECTION("2D form: l_c = D, H_B scales with l_c, the denominator does not change") {
    CroasdaleOptions o;
    o.three_d = false;
    const CroasdaleTerms t = croasdale(in, o);
    CHECK(t.l_c == in.D);
    CHECK(t.L_c == all.L_c);
    CHECK(t.H_B == Approx(all.H_B * in.D / all.l_c).epsilon(1e-12));
    CHECK(t.H_P == all.H_P);
    CHECK(t.H_R == all.H_R);
    CHECK(t.H_L == all.H_L);
    CHECK(t.H_T == all.H_T);
    const double den2 = 1.0 - t.H_B / (in.sigma_f * t.l_c * in.h);
    CHECK(den2 == Approx(den).epsilon(1e-12));
    CHECK(t.H == Approx((t.H_B + t.H_P + t.H_R + t.H_L + t.H_T) / den).epsilon(1e-12));
    CHECK(t.H < all.H);
  }
  SECTION("no rubble: h_r = 0 leaves breaking and turning only") {
    ConeIceInput bare = in;
    bare.h_r = 0.0;
    const CroasdaleTerms t = croasdale(bare);
    CHECK(t.H_P == 0.0);
    CHECK(t.H_R == 0.0);
    CHECK(t.H_L == 0.0);
    CHECK(t.H == Approx((all.H_B + all.H_T) / den).epsilon(1e-12));
  }
}

TEST_CASE("Ralston and Croasdale match an independent Python implementation", "[unit][iso19906]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(ICEDEM_TEST_OUTPUT_DIR) / "iso19906";
  fs::create_directories(dir);
  const fs::path script = dir / "iso19906_reference.py";
  const fs::path cases_file = dir / "cases.txt";
  const fs::path out_file = dir / "python_values.txt";
  fs::remove(out_file);
  {
    std::ofstream s(script);
    s << kPythonScript;
    REQUIRE(s.good());
  }
  const auto cases = python_cases();
  {
    std::ofstream c(cases_file);
    for (const auto& cs : cases) c << case_line(cs) << '\n';
    REQUIRE(c.good());
  }
  const std::string cmd = std::string("\"") + ICEDEM_PYTHON + "\" \"" + script.string() + "\" \"" +
                          cases_file.string() + "\" \"" + out_file.string() + "\"";
  INFO("command: " << cmd);
  REQUIRE(std::system(cmd.c_str()) == 0);

  std::map<std::pair<int, std::string>, double> py;
  {
    std::ifstream f(out_file);
    REQUIRE(f.good());
    int i = 0;
    std::string key;
    double v = 0;
    while (f >> i >> key >> v) py[{i, key}] = v;
  }
  REQUIRE(py.size() == cases.size() * (2 * 10 + 2 * 9));

  double worst = 0.0;
  auto cmp = [&](int i, const std::string& key, double cpp) {
    const auto it = py.find({i, key});
    INFO("case " << i << " " << key);
    REQUIRE(it != py.end());
    const double d = rel_diff(cpp, it->second);
    worst = std::max(worst, d);
    INFO("C++ " << cpp << ", Python " << it->second);
    CHECK(d < 1e-3);
  };
  for (int i = 0; i < static_cast<int>(cases.size()); ++i) {
    const ConeIceInput& in = cases[static_cast<std::size_t>(i)];
    for (const bool water : {true, false}) {
      RalstonOptions o;
      o.use_water_density_in_G = water;
      const RalstonTerms r = ralston(in, o);
      const std::string p = water ? "ralston_" : "ralston_rhoi_";
      cmp(i, p + "G", r.G);
      cmp(i, p + "x", r.x);
      cmp(i, p + "g_R", r.g_R);
      cmp(i, p + "H_B", r.H_B);
      cmp(i, p + "W", r.W);
      cmp(i, p + "f", r.f);
      cmp(i, p + "H_R", r.H_R);
      cmp(i, p + "H", r.H);
      // the elliptic integrals themselves, modulus k = sin(alpha)
      const double k = std::sin(in.alpha * std::numbers::pi / 180.0);
      cmp(i, p + "K", std::comp_ellint_1(k));
      cmp(i, p + "E", std::comp_ellint_2(k));
    }
    for (const bool three_d : {true, false}) {
      CroasdaleOptions o;
      o.three_d = three_d;
      const CroasdaleTerms t = croasdale(in, o);
      const std::string p = three_d ? "croasdale_" : "croasdale2d_";
      cmp(i, p + "L_c", t.L_c);
      cmp(i, p + "l_c", t.l_c);
      cmp(i, p + "xi", t.xi);
      cmp(i, p + "H_B", t.H_B);
      cmp(i, p + "H_P", t.H_P);
      cmp(i, p + "H_R", t.H_R);
      cmp(i, p + "H_L", t.H_L);
      cmp(i, p + "H_T", t.H_T);
      cmp(i, p + "H", t.H);
    }
  }
  // 0.1 % is the bar asked for; two double-precision codings of the same formulas agree to
  // rounding, so anything above 1e-9 means a constant or a term differs on one side.
  INFO("worst relative difference " << worst);
  CHECK(worst < 1e-9);
}

TEST_CASE("Ralston: A-coefficient form, density option, switches, geometry", "[unit][iso19906]") {
  ConeIceInput in;
  in.D_T = 2.0;
  const RalstonTerms r = ralston(in);
  const double rg = in.rho_w * in.g;

  SECTION("the A-coefficient form gives the same total") {
    const double H = (r.A1 * in.sigma_f * in.h * in.h + r.A2 * rg * in.h * in.D * in.D +
                      r.A3 * in.rho_i * in.g * in.h_r * (in.D * in.D - in.D_T * in.D_T)) *
                     r.A4;
    CHECK(H == Approx(r.H).epsilon(1e-12));
    CHECK(r.H == Approx(r.H_B + r.H_R).epsilon(1e-15));
    CHECK(r.x > 1.0);
  }
  SECTION("IceFloe's rho_i in G moves only the breaking term") {
    RalstonOptions o;
    o.use_water_density_in_G = false;
    const RalstonTerms ri = ralston(in, o);
    CHECK(ri.G == Approx(r.G * in.rho_i / in.rho_w).epsilon(1e-14));
    CHECK(ri.H_R == r.H_R);
    CHECK(ri.H_B < r.H_B);  // G grows the breaking load
    const double H =
        (ri.A1 * in.sigma_f * in.h * in.h + ri.A2 * in.rho_i * in.g * in.h * in.D * in.D +
         ri.A3 * in.rho_i * in.g * in.h_r * (in.D * in.D - in.D_T * in.D_T)) *
        ri.A4;
    CHECK(H == Approx(ri.H).epsilon(1e-12));
  }
  SECTION("switches") {
    RalstonOptions o;
    o.ride_up = false;
    const RalstonTerms b = ralston(in, o);
    CHECK(b.H_R == 0.0);
    CHECK(b.H == b.H_B);
    CHECK(b.H_B == r.H_B);
    o.ride_up = true;
    o.breaking = false;
    const RalstonTerms u = ralston(in, o);
    CHECK(u.H_B == 0.0);
    CHECK(u.H == u.H_R);
    CHECK(u.H_R == r.H_R);
  }
  SECTION("a cylinder above the cone (D_T = D) or no ride-up has no ride-up load") {
    ConeIceInput cyl = in;
    cyl.D_T = cyl.D;
    CHECK(ralston(cyl).W == 0.0);
    CHECK(ralston(cyl).H_R == 0.0);
    ConeIceInput flat = in;
    flat.h_r = 0.0;
    CHECK(ralston(flat).H_R == 0.0);
    CHECK(ralston(flat).H_B == r.H_B);
  }
  SECTION("the elliptic integrals agree with IceFloe's Abramowitz & Stegun fits (m1 = cos^2 a)") {
    for (double deg : {30.0, 45.0, 60.0, 70.0}) {
      const double a = deg * std::numbers::pi / 180.0;
      const double m1 = 1.0 - std::sin(a) * std::sin(a);
      const double K = 1.3862944 + 0.1119723 * m1 + 0.0725296 * m1 * m1 +
                       std::log(1.0 / m1) * (0.5 + 0.1213478 * m1 + 0.0288729 * m1 * m1);
      const double E = 1.0 + 0.4630151 * m1 + 0.1077812 * m1 * m1 +
                       std::log(1.0 / m1) * (0.2452727 * m1 + 0.0412496 * m1 * m1);
      INFO(deg << " deg");
      CHECK(std::comp_ellint_1(std::sin(a)) == Approx(K).epsilon(1e-4));
      CHECK(std::comp_ellint_2(std::sin(a)) == Approx(E).epsilon(1e-4));
    }
  }
  SECTION("the load grows with thickness, diameter and friction") {
    ConeIceInput t = in;
    t.h = 1.2;
    CHECK(ralston(t).H_B > r.H_B);
    ConeIceInput d = in;
    d.D = 6.0;
    CHECK(ralston(d).H > r.H);
    ConeIceInput m = in;
    m.mu = 0.2;
    CHECK(ralston(m).H > r.H);
  }
}

TEST_CASE("Breaking frequency band, IEC 61400-3 Annex E", "[unit][iso19906]") {
  const FrequencyBand b = breaking_frequency_band(0.5, 0.25);
  CHECK(b.f_min == Approx(0.5 / (7 * 0.25)).epsilon(1e-15));
  CHECK(b.f_max == Approx(0.5 / (4 * 0.25)).epsilon(1e-15));
  CHECK(b.f_min < b.f_max);
  CHECK(breaking_frequency_band(0.0, 1.0).f_max == 0.0);
  CHECK_THROWS_AS(breaking_frequency_band(-1.0, 1.0), InputError);
  CHECK_THROWS_WITH(breaking_frequency_band(1.0, 0.0), Catch::Contains("h (ice thickness)"));
  CHECK_THROWS_WITH(breaking_frequency_band(kNaN, 1.0), Catch::Contains("v (ice drift"));
}

TEST_CASE("ISO 19906 input validation names the field", "[unit][iso19906]") {
  using Mod = void (*)(ConeIceInput&);
  struct Bad {
    const char* field;
    Mod mod;
  };
  const Bad bad[] = {
      {"h (ice thickness)", [](ConeIceInput& i) { i.h = 0.0; }},
      {"h (ice thickness)", [](ConeIceInput& i) { i.h = -1.0; }},
      {"h (ice thickness)", [](ConeIceInput& i) { i.h = kNaN; }},
      {"D (waterline diameter)", [](ConeIceInput& i) { i.D = 0.0; }},
      {"D_T (cone-top diameter)", [](ConeIceInput& i) { i.D_T = 6.0; }},
      {"D_T (cone-top diameter)", [](ConeIceInput& i) { i.D_T = -0.1; }},
      {"alpha (cone angle", [](ConeIceInput& i) { i.alpha = 0.0; }},
      {"alpha (cone angle", [](ConeIceInput& i) { i.alpha = 90.0; }},
      {"alpha (cone angle", [](ConeIceInput& i) { i.alpha = -30.0; }},
      {"alpha (cone angle", [](ConeIceInput& i) { i.alpha = kNaN; }},
      {"mu (ice-structure friction)", [](ConeIceInput& i) { i.mu = -0.1; }},
      {"mu_i (ice-ice friction)", [](ConeIceInput& i) { i.mu_i = kNaN; }},
      {"sigma_f (flexural strength)", [](ConeIceInput& i) { i.sigma_f = 0.0; }},
      {"E (ice modulus)", [](ConeIceInput& i) { i.E = kNaN; }},
      {"E (ice modulus)", [](ConeIceInput& i) { i.E = -8e9; }},
      {"nu (Poisson ratio)", [](ConeIceInput& i) { i.nu = 0.5; }},
      {"rho_i (ice density)", [](ConeIceInput& i) { i.rho_i = 0.0; }},
      {"rho_i (ice density)", [](ConeIceInput& i) { i.rho_i = 1100.0; }},
      {"rho_w (water density)", [](ConeIceInput& i) { i.rho_w = kNaN; }},
      {"h_r (rubble height", [](ConeIceInput& i) { i.h_r = -1.0; }},
      {"e (rubble porosity)", [](ConeIceInput& i) { i.e = 1.0; }},
      {"theta (rubble slope angle", [](ConeIceInput& i) { i.theta = 0.0; }},
      {"theta (rubble slope angle", [](ConeIceInput& i) { i.theta = 65.0; }},
      {"phi (rubble friction angle", [](ConeIceInput& i) { i.phi = 90.0; }},
      {"c (rubble cohesion)", [](ConeIceInput& i) { i.c = -1.0; }},
      {"g (gravity)", [](ConeIceInput& i) { i.g = 0.0; }},
  };
  REQUIRE_NOTHROW(ConeIceInput{}.validate());
  for (const auto& b : bad) {
    ConeIceInput in;
    b.mod(in);
    INFO("expected field " << b.field);
    CHECK_THROWS_AS(in.validate(), InputError);
    CHECK_THROWS_WITH(in.validate(), Catch::Contains(b.field));
    CHECK_THROWS_WITH(croasdale(in), Catch::Contains(b.field));
    CHECK_THROWS_WITH(ralston(in), Catch::Contains(b.field));
  }
  SECTION("the message carries the value") {
    ConeIceInput in;
    in.alpha = 95.0;
    CHECK_THROWS_WITH(in.validate(), Catch::Contains("95") && Catch::Contains("(0, 90)"));
  }
  SECTION("friction too high for the cone angle") {
    ConeIceInput in;
    in.alpha = 80.0;
    in.theta = 40.0;
    in.mu = 0.2;  // cos 80 - 0.2 sin 80 < 0; 1 - mu g_R < 0
    CHECK_NOTHROW(in.validate());
    CHECK_THROWS_AS(croasdale(in), InputError);
    CHECK_THROWS_WITH(croasdale(in), Catch::Contains("mu (ice-structure friction)"));
    CHECK_THROWS_WITH(ralston(in), Catch::Contains("mu (ice-structure friction)"));
    ConeIceInput shallow;
    shallow.alpha = 10.0;
    shallow.theta = 5.0;
    shallow.mu = 0.2;  // sin 10 - 0.2 cos 10 < 0: blocks cannot turn at the top
    CHECK_THROWS_WITH(croasdale(shallow), Catch::Contains("turning"));
    CroasdaleOptions no_turn;
    no_turn.turning = false;
    CHECK_NOTHROW(croasdale(shallow, no_turn));
  }
  SECTION("Ralston's yield constant") {
    RalstonOptions o;
    o.Y = 0.0;
    CHECK_THROWS_WITH(ralston(ConeIceInput{}, o), Catch::Contains("Y (Ralston"));
  }
}
