// SPDX-License-Identifier: MIT
#pragma once
// Named parameter sets. Sources are cited beside each; '?' marks a value physics-notes could not
// confirm (shared/reference/physics-notes.md §2.4, §3). All values SI (Pa, kg/m^3, K).
#include <array>
#include <string>
#include <string_view>

#include "shatter/core/error.hpp"
#include "shatter/material/eos/linear.hpp"
#include "shatter/material/eos/mie_gruneisen.hpp"
#include "shatter/material/eos/polynomial.hpp"
#include "shatter/material/strength/jh1.hpp"
#include "shatter/material/strength/jh2.hpp"
#include "shatter/material/strength/jhb.hpp"
#include "shatter/material/strength/johnson_cook.hpp"

namespace shatter::material::presets {

inline constexpr double GPa = 1e9, MPa = 1e6;

/// \brief Shear modulus E/(2(1 + nu)) [Pa], validating E > 0 and nu in (-1, 0.5).
inline double shear_modulus_from(std::string_view where, double E, double nu) {
  require_positive(where, "Young's modulus E", E, "Pa");
  require(nu > -1.0 && nu < 0.5, where, "Poisson's ratio nu", nu, "(-1, 0.5)");
  return E / (2.0 * (1.0 + nu));
}

/// \brief SiC JH-1: chapter table 7.1 (Holmquist & Johnson 2002, J. Appl. Phys. 91, 5858).
/// G from E = 449 GPa, nu = 0.16 (193.5 GPa; HJ 2002 give 193 ?). The table has no C: 0.009
/// is from HJ 2002 via physics-notes (?). EPFMIN = 0 (chapter eq. 7.7).
inline JH1<Polynomial<double>> sic_jh1() {
  Jh1Params<double> q;
  q.G = shear_modulus_from("sic-jh1", 449 * GPa, 0.16);
  q.P1 = 2.5 * GPa, q.S1 = 7.1 * GPa, q.P2 = 10.0 * GPa, q.S2 = 12.2 * GPa;
  q.T = 0.75 * GPa, q.alpha = 0.40, q.sfmax = 1.3 * GPa;
  q.C = 0.009;  // ?
  q.Pmax = 99.75 * GPa, q.epf_min = 0.0, q.epf_max = 1.2, q.beta = 1.0;
  return {Polynomial<double>(3215, 220 * GPa, 361 * GPa, 0), q};
}

/// \brief B4C JH-2: Johnson & Holmquist 1999, J. Appl. Phys. 85, 8060 ([L] in the notes).
/// P_HEL and sigma_HEL are solved from HEL = 19 GPa by eq. 7.11 (the paper's 8.71 / 15.4 agree).
inline JH2<Polynomial<double>> b4c_jh2() {
  Jh2Params<double> q;
  q.G = 197 * GPa, q.A = 0.927, q.N = 0.67, q.B = 0.7, q.M = 0.85, q.C = 0.005;
  q.sfmax = 0.2, q.T = 0.26 * GPa, q.HEL = 19.0 * GPa, q.D1 = 0.001, q.D2 = 0.5, q.beta = 1.0;
  return {Polynomial<double>(2510, 233 * GPa, -593 * GPa, 2800 * GPa), q};
}

/// \brief Float glass JH-2: Holmquist et al. 1995 / Cronin 2003 (A, B, C, M, N, G, rho [V]).
/// T = 0.15 GPa ?, SFMAX = 0.5 ?, D1 = 0.053 ?, D2 = 0.85 ?, beta = 1 ?. P_HEL solved (2.92).
inline JH2<Polynomial<double>> glass_jh2() {
  Jh2Params<double> q;
  q.G = 30.4 * GPa, q.A = 0.93, q.N = 0.77, q.B = 0.088, q.M = 0.35, q.C = 0.003;
  q.T = 0.15 * GPa, q.sfmax = 0.5, q.D1 = 0.053, q.D2 = 0.85, q.beta = 1.0;  // ? (see above)
  q.HEL = 5.95 * GPa;
  return {Polynomial<double>(2530, 45.4 * GPa, -138 * GPa, 290 * GPa), q};
}

/// \brief The illustrative JH-2 ceramic of Johnson & Holmquist 1994 (AIP CP 309, 981) ([L]).
/// No SFMAX is tabulated: none is applied. P_HEL solved (1.46), sigma_HEL 1.99.
inline JH2<Polynomial<double>> ceramic_jh2_1994() {
  Jh2Params<double> q;
  q.G = 90.16 * GPa, q.A = 0.93, q.N = 0.6, q.B = 0.31, q.M = 0.6, q.C = 0.0;
  q.T = 0.2 * GPa, q.HEL = 2.79 * GPa, q.D1 = 0.005, q.D2 = 1.0, q.beta = 1.0;
  return {Polynomial<double>(3700, 130.95 * GPa, 0, 0), q};
}

/// \brief ILLUSTRATIVE AlN-like JHB set. The constants of Johnson, Holmquist & Beissel 2003
/// (J. Appl. Phys. 94, 1639) could not be found or checked here, so every value below is chosen
/// only to exercise the model (HEL about 9.5 GPa, a phase change between mu = 0.08 and 0.30);
/// do not use it for AlN predictions.
inline JHB<Polynomial<double>> aln_jhb_illustrative() {
  JhbParams<double> q;
  q.G = 127 * GPa, q.sigma_i = 4.0 * GPa, q.P_i = 1.5 * GPa, q.sigma_imax = 6.5 * GPa;
  q.sigma_f = 0.2 * GPa, q.P_f = 1.5 * GPa, q.sigma_fmax = 2.0 * GPa, q.T = 0.32 * GPa;
  q.C = 0.0, q.D1 = 0.016, q.n = 1.0, q.eps_fmax = 1.2, q.beta = 1.0;
  q.phase_change = true, q.mu1 = 0.08, q.mu2 = 0.30, q.mu0 = 0.10;
  q.K1b = 250 * GPa, q.K2b = 300 * GPa, q.K3b = 0;
  return {Polynomial<double>(3226, 201 * GPa, 260 * GPa, 0), q};
}

/// \brief 4340 steel (Rc 30) JC: strength Johnson & Cook 1983 (A 792 MPa, B 510 MPa, n 0.26,
/// C 0.014, m 1.03, T_m 1793 K; rho 7830, G 77.5 GPa, cp 477 [V indirectly]); damage JC 1985
/// 0.05, 3.44, -2.12, 0.002, 0.61 (?). T_room 293 K ?. Mie-Grueneisen 4578 m/s, 1.33, 1.67,
/// a 0.43 (Steinberg 1991 [L]).
inline JohnsonCook<MieGruneisen<double>> steel4340_jc() {
  JohnsonCookParams<double> q;
  q.G = 77.5 * GPa, q.A = 792 * MPa, q.B = 510 * MPa, q.n = 0.26, q.C = 0.014, q.m = 1.03;
  q.T_room = 293, q.T_melt = 1793, q.cp = 477, q.chi = 0.9;
  q.D1 = 0.05, q.D2 = 3.44, q.D3 = -2.12, q.D4 = 0.002, q.D5 = 0.61;  // ?
  return {MieGruneisen<double>(7830, 4578, 1.33, 1.67, 0.43), q};
}

/// \brief Al 2024-T351 JC: strength JC 1983 (265 MPa, 426 MPa, 0.34, 0.015, 1.0, T_m 775 K
/// [L]); damage 0.13, 0.13, -1.5, 0.011, 0 (Johnson & Holmquist 1989 ?). G 27.6 GPa ? and
/// cp 875 J/(kg K) ? are handbook values not in the notes. MG 5328 m/s, 1.338, 2.0, 0.48 [L].
inline JohnsonCook<MieGruneisen<double>> al2024_jc() {
  JohnsonCookParams<double> q;
  q.G = 27.6 * GPa, q.A = 265 * MPa, q.B = 426 * MPa, q.n = 0.34, q.C = 0.015, q.m = 1.0;
  q.T_room = 293, q.T_melt = 775, q.cp = 875, q.chi = 0.9;          // G, cp: ?
  q.D1 = 0.13, q.D2 = 0.13, q.D3 = -1.5, q.D4 = 0.011, q.D5 = 0.0;  // ?
  return {MieGruneisen<double>(2785, 5328, 1.338, 2.0, 0.48), q};
}

/// \brief Al 2024-T3 JC: strength A 369 MPa, B 684 MPa, n 0.73, C 0.0083, m 1.7 (Lesuer 2000,
/// DOT/FAA/AR-00/25, as physics-notes §3 lists it ?); T_m 775 K, damage, G, cp and the EOS as
/// 2024-T351 (al2024_jc) ?. The conoid example's backing.
inline JohnsonCook<MieGruneisen<double>> al2024t3_jc() {
  JohnsonCookParams<double> q;
  q.G = 27.6 * GPa, q.A = 369 * MPa, q.B = 684 * MPa, q.n = 0.73, q.C = 0.0083, q.m = 1.7;
  q.T_room = 293, q.T_melt = 775, q.cp = 875, q.chi = 0.9;          // T_m, G, cp: ?
  q.D1 = 0.13, q.D2 = 0.13, q.D3 = -1.5, q.D4 = 0.011, q.D5 = 0.0;  // as 2024-T351 ?
  return {MieGruneisen<double>(2785, 5328, 1.338, 2.0, 0.48), q};
}

/// \brief Al 6061-T6 JC: A 324 MPa, B 114 MPa, n 0.42 (B, n [V] Payette al_6061.py), C 0.002,
/// m 1.34, T_m 925 K [L]?; damage -0.77, 1.45, -0.47, 0, 1.6 (?). G 26 GPa ? and cp 896 ? are
/// handbook values not in the notes. MG 5240 m/s, 1.40, 1.97 [V], a 0.48 [L].
inline JohnsonCook<MieGruneisen<double>> al6061_jc() {
  JohnsonCookParams<double> q;
  q.G = 26.0 * GPa, q.A = 324 * MPa, q.B = 114 * MPa, q.n = 0.42, q.C = 0.002, q.m = 1.34;
  q.T_room = 293, q.T_melt = 925, q.cp = 896, q.chi = 0.9;          // G, cp: ?
  q.D1 = -0.77, q.D2 = 1.45, q.D3 = -0.47, q.D4 = 0.0, q.D5 = 1.6;  // ?
  return {MieGruneisen<double>(2703, 5240, 1.40, 1.97, 0.48), q};
}

/// \brief 42CrMo4 steel JC, the Taylor-bar set of DynELA's impact samples (pantale/DynELA-v.-4.0,
/// Documentation/Samples-Impacts.tex, as impact-cases.md §4 T1 gives it): A 806 MPa, B 614 MPa,
/// n 0.168, C 0.0089 (reference rate 1/s), m 1.1, E 206.9 GPa, nu 0.3, rho 7830 kg/m^3,
/// cp 460 J/(kg K), T_m 1540 C, T_0 20 C, Taylor-Quinney 0.9. Hypoelastic with the linear EOS
/// K = E / (3 (1 - 2 nu)) = 172.4 GPa and G = E / (2 (1 + nu)) = 79.6 GPa, as the FEM reference
/// runs (no EOS is given there). No damage constants are given: failure off.
inline JohnsonCook<Linear<double>> steel42crmo4_jc() {
  constexpr double E = 206.9 * GPa, nu = 0.3;
  JohnsonCookParams<double> q;
  q.G = E / (2 * (1 + nu)), q.A = 806 * MPa, q.B = 614 * MPa, q.n = 0.168, q.C = 0.0089;
  q.m = 1.1, q.T_room = 293.15, q.T_melt = 1540 + 273.15, q.cp = 460, q.chi = 0.9;
  q.failure = false;
  return {Linear<double>(7830, E / (3 * (1 - 2 * nu))), q};
}

/// \brief OFHC copper JC: strength Johnson & Cook 1983 (A 90 MPa, B 292 MPa, n 0.31, C 0.025,
/// m 1.09, T_m 1356 K), damage Johnson & Cook 1985 (0.54, 4.89, -3.03, 0.014, 1.12), as
/// physics-notes §3 lists them [L]; G 46 GPa and cp 383 J/(kg K) (the 1983 paper's table ?).
/// Mie-Grueneisen rho0 8930 kg/m^3, C0 3940 m/s, S1 1.489, Gamma0 2.02, a 0.47 (Steinberg 1991
/// [L]).
inline JohnsonCook<MieGruneisen<double>> cu_ofhc_jc() {
  JohnsonCookParams<double> q;
  q.G = 46 * GPa, q.A = 90 * MPa, q.B = 292 * MPa, q.n = 0.31, q.C = 0.025, q.m = 1.09;
  q.T_room = 293, q.T_melt = 1356, q.cp = 383, q.chi = 0.9;
  q.D1 = 0.54, q.D2 = 4.89, q.D3 = -3.03, q.D4 = 0.014, q.D5 = 1.12;
  return {MieGruneisen<double>(8930, 3940, 1.489, 2.02, 0.47), q};
}

/// \brief Names accepted by visit_preset, in a stable order.
inline constexpr std::array<std::string_view, 11> preset_names() {
  return {"sic-jh1",      "b4c-jh2",   "glass-jh2",   "ceramic-jh2-1994", "aln-jhb-illustrative",
          "steel4340-jc", "al2024-jc", "al2024t3-jc", "al6061-jc",        "42crmo4-jc",
          "cu-ofhc-jc"};
}

/// \brief Calls f(model) with the concrete model type of preset `name`, its failure algorithm
/// switched on or off (`failure = false` gives the "damage off" variant). Throws ParameterError
/// listing the valid names when `name` is unknown.
template <class F>
void visit_preset(std::string_view name, F&& f, bool failure = true) {
  if (name == "sic-jh1") {
    f(sic_jh1().with_failure(failure));
    return;
  }
  if (name == "b4c-jh2") {
    f(b4c_jh2().with_failure(failure));
    return;
  }
  if (name == "glass-jh2") {
    f(glass_jh2().with_failure(failure));
    return;
  }
  if (name == "ceramic-jh2-1994") {
    f(ceramic_jh2_1994().with_failure(failure));
    return;
  }
  if (name == "aln-jhb-illustrative") {
    f(aln_jhb_illustrative().with_failure(failure));
    return;
  }
  if (name == "steel4340-jc") {
    f(steel4340_jc().with_failure(failure));
    return;
  }
  if (name == "al2024-jc") {
    f(al2024_jc().with_failure(failure));
    return;
  }
  if (name == "al2024t3-jc") {
    f(al2024t3_jc().with_failure(failure));
    return;
  }
  if (name == "al6061-jc") {
    f(al6061_jc().with_failure(failure));
    return;
  }
  if (name == "42crmo4-jc") {
    f(steel42crmo4_jc());  // no damage constants: failure stays off
    return;
  }
  if (name == "cu-ofhc-jc") {
    f(cu_ofhc_jc().with_failure(failure));
    return;
  }
  std::string valid;
  for (auto n : preset_names()) valid += (valid.empty() ? "" : ", ") + std::string(n);
  throw ParameterError("unknown material preset '" + std::string(name) +
                       "'; valid presets: " + valid);
}

}  // namespace shatter::material::presets
