# The caption of every figure, in the paper's numbering: the front page of the report
# (results/report/index.html) shows each figure with its own. Theory figures are drawn for each
# polar set; URANS figures from the campaign or the committed summaries.
theory:
  fig4:
    title: "Fig. 4: curvature of the steady lift curve"
    caption: >-
      The steady lift curve C_L,s(α) (smoothing cubic spline of the polar, dots: data) with the
      sign of its curvature shaded. Eq. (5.13) predicts a lift enhancement where C''_L,s > 0
      (green, near troughs) and a deficiency where C''_L,s < 0 (red, near peaks); dashed lines
      mark the peaks and troughs.
  fig5a:
    title: "Fig. 5(a): static polar and suction"
    caption: >-
      The static C_L, C_D and C_L tan α, the suction force C_S of (5.16) with the skin-friction
      drag C_D,f named in the title, and the suction parameter k_S of (5.17) (right axis;
      dotted: the potential-flow value 2π). Shaded: the bands of C_L,s and k_S over an ensemble
      of fits of the polar (`uncertainty` in the config: wild-bootstrapped points, 5–95 % by
      default).
  fig5b:
    title: "Fig. 5(b): thrust control parameter of plunging"
    caption: >-
      χ_T of plunging (χ_T > 0: thrust) from the engine's derivation: total with k_S(α) (the
      (5.14) bracket with C'² and the (5.18) terms), without the k_S-derivatives, with no
      suction and with full suction k_S = 2π. Tests (5.14), (5.18).
      Hatched grey: α* where the paper's series is invalid (its error against the same ROM
      averaged at the actual motion exceeds the change it predicts, or x̄_s leaves the
      chord); light grey: caution (error beyond a quarter of the change, or the
      oscillation crosses a peak, trough or change of curvature of C_L,s). The verdict
      comes from the mathematics (rom.analysis.validity), not from URANS; it is the
      `validity_*` columns of the prediction table. Purple: the stall-aware ROM
      (Kirchhoff's lift at the lagged x_s) averaged at finite amplitude on PCHIP through
      the polar's points, with the configured τ̂₁ (the paper's 2): the best model of the
      URANS ranking fitted to nothing (model_ranking.csv); trust it where the series is
      shaded. The cross-validated τ̂₁ is not used: its folds are the cases it is scored
      on.
  fig6:
    title: "Fig. 6: thrust control parameter of pitching"
    caption: >-
      −ΔC̄_D/(A_α²/4) of pitching for the configured reduced frequencies and pitch axes a
      (k_α̇ = π(1 − 2a)). Tests (5.19) as derived (see the errata for the printed form).
      Shaded: α* where the series' drag verdict is not valid for at least one curve (hatched:
      invalid; light: caution; rom.analysis.validity, the validity_CD column of the table).
  fig7:
    title: "Fig. 7: steady and mean separation point"
    caption: >-
      The steady separation point x0(α) from Kirchhoff's relation (5.21) and the mean
      separation x̄_s under plunging at the configured A_eff and k, from the derived (5.20),
      drawn only inside the chord.
      Crosses mark angles where x0 fell outside [0, 1] and was clipped.
      Hatched grey: α* where the paper's series is invalid (its error against the same ROM
      averaged at the actual motion exceeds the change it predicts, or x̄_s leaves the
      chord); light grey: caution (error beyond a quarter of the change, or the
      oscillation crosses a peak, trough or change of curvature of C_L,s). The verdict
      comes from the mathematics (rom.analysis.validity), not from URANS; it is the
      `validity_*` columns of the prediction table. Purple: the stall-aware ROM
      (Kirchhoff's lift at the lagged x_s) averaged at finite amplitude on PCHIP through
      the polar's points, with the configured τ̂₁ (the paper's 2): the best model of the
      URANS ranking fitted to nothing (model_ranking.csv); trust it where the series is
      shaded. The cross-validated τ̂₁ is not used: its folds are the cases it is scored
      on.
  fig8:
    title: "Fig. 8: added-mass thrust of pitching"
    caption: >-
      The added-mass part of χ_T of pitching (algebraic added mass, τ_v = 0, minus the paper's
      lagged law) at several reduced frequencies; quadratic in k. Tests (5.23).
      Shaded: α* where the series' drag verdict is not valid for at least one curve (hatched:
      invalid; light: caution; rom.analysis.validity, the validity_CD column of the table).
  fig9a:
    title: "Fig. 9(a): lift enhancement and deficiency"
    caption: >-
      The steady lift curve and the mean lift of plunging at the configured k and A_eff
      predicted by the derived (5.13), with its band over an ensemble of fits of the polar
      (`uncertainty` in the config: wild-bootstrapped points × the spline fits the series can
      use).
      Hatched grey: α* where the paper's series is invalid (its error against the same ROM
      averaged at the actual motion exceeds the change it predicts, or x̄_s leaves the
      chord); light grey: caution (error beyond a quarter of the change, or the
      oscillation crosses a peak, trough or change of curvature of C_L,s). The verdict
      comes from the mathematics (rom.analysis.validity), not from URANS; it is the
      `validity_*` columns of the prediction table. Purple: the stall-aware ROM
      (Kirchhoff's lift at the lagged x_s) averaged at finite amplitude on PCHIP through
      the polar's points, with the configured τ̂₁ (the paper's 2): the best model of the
      URANS ranking fitted to nothing (model_ranking.csv); trust it where the series is
      shaded. The cross-validated τ̂₁ is not used: its folds are the cases it is scored
      on.
  fig12:
    title: "Fig. 12: leading-edge suction parameter"
    caption: >-
      LESP (6.1) = sin α* + (ḣ/U) C(k) with Theodorsen's C(k) from Hankel functions (4.12),
      over the plunging cycle, against the critical value 0.35 postulated for NACA 0012 at
      Re 5e5; crosses mark the first crossing.
urans:
  fig9a:
    title: "Fig. 9(a), URANS: mean lift of plunging"
    caption: >-
      The solver's static C_L,s with the averaged mean lift (5.13) evaluated on it and the
      URANS plunging means (OpenFOAM v1912, k-ω SST, NACA 0012, Re 5·10⁵, k = 0.5,
      A_eff = 5°). Shaded: the theory's band over an ensemble of fits of the URANS polar
      (wild-bootstrapped points): past stall the scatter of the static points alone moves the
      predicted mean lift by several tenths.
  fig9b:
    title: "Fig. 9(b): mean-lift change, URANS and theory"
    caption: >-
      ΔC̄_L of the URANS cases against the theory (5.13), the ROM (4.17) at the URANS amplitude
      on the same fitted polar (what the O(ε²) truncation drops) and the quasi-steady mean of
      the static data over α_eff(t) (what the smoothing spline changes), and Øye's engineering
      dynamic-stall model (1991, published lag 3 c/U) on the same spline and on PCHIP through the
      static points, the stall-aware ROMs and Hansen–Gaunaa–Madsen's model on PCHIP, and the
      stall-aware ROM with its separation lag fitted on the other half of the cases
      (model_ranking.csv ranks them all and says what each fitted). Error bars: the bands over
      an ensemble of fits of the URANS polar (wild-bootstrapped points × fit choices; the theory
      on splines only, the finite-amplitude models on splines and PCHIP), clipped at the axes
      where the series on the spline weighted by the points' uncertainty leaves them.
  fig10:
    title: "Fig. 10: lift over the last cycle"
    caption: >-
      URANS C_L over the last plunging cycle at α* = 15° and 20° against the quasi-steady
      C_L,s(α_eff(t)) of the static polar.
  fig11:
    title: "Fig. 11: vorticity at α* = 20°"
    caption: >-
      Vorticity ω_z c/U (clipped at ±20) at eight phases of the last plunging cycle at
      α* = 20°.
  fig12:
    title: "Fig. 12, URANS: LESP and lift"
    caption: >-
      LESP (6.1) of the cases' kinematics against its critical value, with the URANS lift over
      the cycle.
  fig13:
    title: "Fig. 13: vorticity at α* = 15°"
    caption: >-
      Vorticity ω_z c/U (clipped at ±20) at eight phases of the last plunging cycle at
      α* = 15°.
  fig14:
    title: "Fig. 14: thrust control parameter, URANS and theory"
    caption: >-
      χ_T of the theory (5.14) + (5.18) and of the ROM at the URANS amplitude against the URANS
      χ_T by (6.2), with the sign of the erratum (thrust > 0). Shaded: the theory's band over
      an ensemble of fits of the URANS polar.
  fig15:
    title: "Fig. 15: lift spectrum"
    caption: >-
      Lift spectrum of the plunging case against the static case at 20°: lock-in of the wake to
      the forcing.
  static_hysteresis:
    title: "The two branches of the static URANS polar past stall"
    caption: >-
      C_L,s and C_D,s of an upward sweep (each angle's URANS from the final state of the angle
      below) and a downward one from the top angle (cfd.branches), against the campaign's polar,
      whose angles each started afresh and may land in either the low-lift separated or the
      shedding high-lift state.
  regime_lift_change:
    title: "Where each model holds (1): the mean-lift change per regime"
    caption: >-
      ΔC̄_L of plunging against α*, one panel per regime of (k, A_eff) of the sweep and of the
      regime sweep (cfd.regime; coarse mesh, the campaign's settings): the URANS (stars) and
      the models on the URANS polar. The paper's ε-analysis predicts how ΔC̄_L scales with
      amplitude and frequency; here each model meets cases at other k and A_eff than the
      sweep's.
  regime_error_map:
    title: "Where each model holds (2): its error per regime"
    caption: >-
      The RMS error of ΔC̄_L of each model in each regime of (k, A_eff) and over every scored
      case, from model_ranking_by_regime.csv: the regime of validity that the ε-analysis
      implies, measured. The cross-validated stall-aware ROM takes its separation lag from the
      other regimes (leave-one-regime-out).
  mesh_static_polars:
    title: "The static polar of each mesh"
    caption: >-
      C_L,s (with each point's standard uncertainty) and C_D,s against α of the static URANS
      polar each mesh's plunges are scored on (cfd.mesh_references; solid), and of that mesh's
      upward sweep past stall where its reference has one (branches/polar_up.csv: each angle
      started from the last; dashed). The coarse campaign's angles each started afresh and
      some settled into a quiet low-lift state; the medium polar is an upward sweep. On like
      histories the meshes agree past stall within a few per cent; what the mesh moves is the
      angle where the lift drops (the coarse mesh between 15° and 16°, the medium between 16°
      and 17°), and so the static reference of a plunge whose oscillation spans it.
  mesh_lift_change:
    title: "The mean-lift change per mesh"
    caption: >-
      ΔC̄_L of plunging (k = 0.5, A_eff = 5°) against α*, one panel per mesh
      (cfd.mesh_references): each mesh's URANS (stars), against its own static lift, and the
      models on that mesh's own polar. A mesh's case whose oscillation leaves its polar (a polar
      still being run) is not drawn (meshes/mesh_validation.csv names it).
  mesh_sensitivity:
    title: "Mesh sensitivity of the static URANS polar"
    caption: >-
      C_L,s and C_D,s in the attached range on the campaign's mesh level and on a finer one
      (cfd.mesh_study), with the change in per cent.
