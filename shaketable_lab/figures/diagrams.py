"""The paper's schematic figures, drawn from code: Fig. 1, 2, 3 and 4.

Each function returns a :class:`matplotlib.figure.Figure` with a
one-sentence description attached as its alt text; nothing here computes
results.
"""

from __future__ import annotations

from matplotlib.patches import Circle, FancyArrowPatch, FancyBboxPatch, Polygon, Rectangle

from shaketable_lab.figures.style import COLORS, figure_style, new_figure, set_alt_text
from shaketable_lab.result_table import format_number

__all__ = ["fig1_hosidf_fft", "fig2_tuning_flowchart", "fig3_shake_table", "fig4_block_diagram"]


def _canvas(width, height, size):
    fig, ax = new_figure(figsize=size)
    ax.set_xlim(0, width)
    ax.set_ylim(0, height)
    ax.set_aspect("equal")
    ax.axis("off")
    return fig, ax


def _box(ax, x, y, w, h, text, color=COLORS["block"], fontsize=9, shape="round"):
    style = "round,pad=0.02,rounding_size=0.15" if shape == "round" else "square,pad=0.02"
    ax.add_patch(FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle=style, fc=color,
                                ec="#333333", lw=1.0))
    ax.text(x, y, text, ha="center", va="center", fontsize=fontsize)


def _arrow(ax, p, q, text=None, offset=(0, 0.18), fontsize=8, **kw):
    ax.add_patch(FancyArrowPatch(p, q, arrowstyle="-|>", mutation_scale=11, lw=1.0,
                                 color="#333333", shrinkA=0, shrinkB=0, **kw))
    if text:
        ax.text((p[0] + q[0]) / 2 + offset[0], (p[1] + q[1]) / 2 + offset[1], text,
                ha="center", va="bottom", fontsize=fontsize)


def _sum(ax, x, y, r=0.18, signs=""):
    ax.add_patch(Circle((x, y), r, fc="white", ec="#333333", lw=1.0))
    ax.text(x, y, "Σ", ha="center", va="center", fontsize=9)
    for s, (dx, dy) in zip(signs, [(-0.32, 0.12), (0.12, -0.34), (0.12, 0.26)]):
        ax.text(x + dx, y + dy, s, fontsize=8, ha="center")


def fig1_hosidf_fft():
    """Fig. 1: the HOSIDF model (virtual harmonic generator) and its estimation by FFT.

    The measured input u and output y both enter the FFT (one transform per
    whole period), whose single-sided bins give :math:`H_k = Y(k\\omega_0)/U(\\omega_0)^k`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    with figure_style():
        fig, ax = _canvas(12, 7.0, (10, 5.9))
        ax.set_title("Fig. 1 — HOSIDFs: a virtual harmonic generator, estimated by FFT")
        _box(ax, 1.1, 4.6, 1.8, 0.8, "$u(t)=\\gamma\\cos(\\omega_0 t+\\varphi_0)$\n(Eq. 1)")
        _box(ax, 4.2, 5.6, 2.2, 0.8, "nonlinear system\n(stable, SISO)", COLORS["nonlinear"])
        _arrow(ax, (2.0, 4.9), (3.1, 5.5))
        # u also goes to the FFT: up from the input box, over the top, down into the FFT box
        ax.plot([1.1, 1.1, 9.75], [5.0, 6.55, 6.55], color="#333333", lw=1.0)
        _arrow(ax, (9.75, 6.55), (9.75, 6.0))
        ax.text(5.5, 6.62, "u(t), measured", ha="center", va="bottom", fontsize=8)
        # virtual harmonic generator
        ax.add_patch(Rectangle((2.9, 0.9), 5.3, 3.8, fill=False, ls="--", ec="#555555"))
        ax.text(5.55, 4.45, "virtual harmonic generator", ha="center", fontsize=9, style="italic")
        rows = (("0", 3.85), ("1", 3.05), ("2", 2.25), ("K", 1.25))  # k = 0, 1, 2, …, K
        for k, y in rows:
            _box(ax, 4.0, y, 1.7, 0.55, f"$\\gamma^{{{k}}}\\cos({k}(\\omega_0 t+\\varphi_0))$", fontsize=7)
            _box(ax, 6.3, y, 1.5, 0.55, f"$H_{{{k}}}(\\omega_0,\\gamma)$", fontsize=8)
            _arrow(ax, (4.85, y), (5.55, y))
            _arrow(ax, (7.05, y), (7.78, 2.6))
            _arrow(ax, (2.0, 4.4), (3.15, y))
        ax.text(4.0, 1.6, "⋮", ha="center", va="bottom", fontsize=10)
        ax.text(6.3, 1.6, "⋮", ha="center", va="bottom", fontsize=10)
        _sum(ax, 7.95, 2.6)
        _arrow(ax, (8.13, 2.6), (8.9, 2.6))
        ax.text(8.6, 2.72, "y(t)\n(Eq. 2)", ha="center", va="bottom", fontsize=8)
        _arrow(ax, (5.3, 5.6), (9.2, 5.6), "y(t), measured")
        # FFT estimation
        _box(ax, 10.3, 5.6, 2.2, 0.8, "FFT per period\n$U(\\omega_0)$, $Y(k\\omega_0)$")
        _box(ax, 10.3, 3.9, 2.2, 1.1, "single-sided:\n$U_s(\\omega)=2U_d(\\omega),\\ \\omega>0$\n"
             "$U_s(0)=U_d(0)$", fontsize=8)
        _box(ax, 10.3, 2.2, 2.2, 0.9, "$H_k=\\dfrac{Y(k\\omega_0)}{U(\\omega_0)^k}$", fontsize=10)
        _arrow(ax, (10.3, 5.2), (10.3, 4.45))
        _arrow(ax, (10.3, 3.35), (10.3, 2.65))
        ax.text(6, 0.35, "The generator reproduces the steady-state output harmonic by harmonic; "
                "the FFT of the measured u and y estimates each $H_k$.", ha="center", fontsize=8)
    return set_alt_text(fig, (
        "Fig. 1 block diagram: a sinusoidal input u = γ cos(ω0 t + φ0) drives a stable single-input "
        "nonlinear system, modelled as a virtual harmonic generator of branches k = 0, 1, 2 … K, each γ^k cos(k(ω0 t + φ0)) weighted by H_k and summed into y, while the "
        "FFT of each period of the measured u and y estimates H_k = Y(kω0)/U(ω0)^k"))


def fig2_tuning_flowchart():
    """Fig. 2: the feedforward design algorithm as a flowchart.

    Returns
    -------
    matplotlib.figure.Figure
    """
    steps = [
        ("start: FF = 0", COLORS["nonlinear"]),
        ("apply the sinusoidal reference,\nsimulate or measure N + 1 periods", COLORS["block"]),
        ("drop the first period (transient);\nFFT of each period of r and y", COLORS["block"]),
        ("mean and variance of the mean (Eq. 3–4);\nη-significance test (Eq. 8)", COLORS["block"]),
        ("cost J(FF) over the significant\nharmonics k ≥ 2 (Eq. 7)", COLORS["block"]),
    ]
    with figure_style():
        fig, ax = _canvas(10, 11, (7.2, 8.0))
        ax.set_title("Fig. 2 — feedforward design by the HOSIDF cost")
        ys = [10.2, 8.8, 7.4, 6.0, 4.6]
        for (text, color), y in zip(steps, ys):
            _box(ax, 4.0, y, 5.0, 0.95, text, color)
        for y0, y1 in zip(ys[:-1], ys[1:]):
            _arrow(ax, (4.0, y0 - 0.48), (4.0, y1 + 0.48))
        ax.add_patch(Polygon([[4.0, 3.85], [5.6, 3.2], [4.0, 2.55], [2.4, 3.2]], closed=True,
                             fc="white", ec="#333333"))
        ax.text(4.0, 3.2, "more FF on\nthe grid?", ha="center", va="center", fontsize=9)
        _arrow(ax, (4.0, 4.12), (4.0, 3.85))
        _box(ax, 8.3, 3.2, 2.6, 0.95, "next FF (same\nnoise seed)", COLORS["block"])
        _arrow(ax, (5.6, 3.2), (7.0, 3.2), "yes", offset=(0, 0.05))
        _arrow(ax, (8.3, 3.68), (8.3, 8.8))
        _arrow(ax, (8.3, 8.8), (6.5, 8.8))
        _box(ax, 4.0, 1.8, 5.0, 0.9, "refine the grid around the best FF\n(J jumps: no smooth minimiser)",
             COLORS["block"])
        _arrow(ax, (4.0, 2.55), (4.0, 2.25), "no", offset=(0.3, -0.15))
        _box(ax, 4.0, 0.6, 5.0, 0.75, "FF* = argmin J (middle of a J = 0 band)", COLORS["nonlinear"])
        _arrow(ax, (4.0, 1.35), (4.0, 0.98))
    return set_alt_text(fig, (
        f"Fig. 2 flowchart of the feedforward design: {len(steps)} steps in a column (start at FF = 0, "
        "run N + 1 periods, drop the first and FFT each period, average and test significance by Eq. 3–4 "
        "and 8, compute J over the significant k ≥ 2 by Eq. 7), then a loop to the next FF on the grid "
        "with the same noise seed, a refinement around the best FF, and FF* = argmin J"))


def fig3_shake_table(plant=None):
    """Fig. 3: schematic of the shake table (stage, motor, lead screw, encoder, accelerometer).

    Parameters
    ----------
    plant : PlantParameters or None
        Whose numbers the drawing states (default
        :data:`~shaketable_lab.model.plant.PAPER_PLANT`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from shaketable_lab.model.plant import PAPER_PLANT

    plant = PAPER_PLANT if plant is None else plant
    pitch, kt = format_number(plant.screw_pitch_m_per_rev, 4), format_number(plant.torque_constant_nm_per_a, 3)
    load, mass = format_number(plant.load_mass_kg, 4), format_number(plant.total_mass_kg, 4)
    with figure_style():
        fig, ax = _canvas(12, 6, (10, 5))
        ax.set_xlim(-1.0, 12.0)  # room for the motor and encoder left of the base
        ax.set_title("Fig. 3 — the shake table (schematic, not to scale)")
        ax.add_patch(Rectangle((0.5, 0.6), 11, 0.5, fc="#cccccc", ec="#333333"))
        ax.text(6, 0.3, "base", ha="center", fontsize=9)
        for y in (2.35, 3.05):  # two guide shafts
            ax.add_patch(Rectangle((1.9, y), 9.2, 0.12, fc="#999999", ec="#555555"))
        ax.add_patch(Rectangle((1.7, 1.1), 0.35, 2.6, fc="#bbbbbb", ec="#333333"))
        ax.add_patch(Rectangle((10.95, 1.1), 0.35, 2.6, fc="#bbbbbb", ec="#333333"))
        # lead screw
        ax.plot([0.9, 11.0], [1.75, 1.75], color="#444444", lw=3)
        for x in range(2, 11):
            ax.plot([x, x + 0.3], [1.6, 1.9], color="#777777", lw=1)
        ax.text(8.8, 1.25, f"lead screw, $P_b$ = {pitch} m/rev", fontsize=8)
        # motor and encoder
        ax.add_patch(Rectangle((-0.2, 1.3), 1.1, 0.9, fc="#8fa8c8", ec="#333333"))
        ax.text(0.35, 2.45, f"BLDC motor\n$K_t$ = {kt} N·m/A", ha="center", fontsize=8)
        ax.add_patch(Rectangle((-0.55, 1.45), 0.35, 0.6, fc="#f2d06b", ec="#333333"))
        ax.text(-0.4, 1.0, "encoder", ha="center", fontsize=8)
        # stage with load and accelerometer
        ax.add_patch(Rectangle((4.2, 2.2), 3.2, 1.2, fc="#d9e4f2", ec="#333333"))
        ax.text(5.8, 2.75, "stage (linear bearings)", ha="center", fontsize=8)
        ax.add_patch(Rectangle((4.8, 3.4), 2.0, 0.9, fc="#c9b79c", ec="#333333"))
        ax.text(5.8, 3.85, f"load {load} kg", ha="center", fontsize=8)
        ax.add_patch(Rectangle((6.95, 3.4), 0.35, 0.35, fc="#e377c2", ec="#333333"))
        ax.text(7.6, 3.55, "accelerometer", fontsize=8, va="center")
        _arrow(ax, (5.0, 4.9), (6.6, 4.9), f"x (position), total moving mass $M_t$ = {mass} kg")
    return set_alt_text(fig, (
        f"Fig. 3 schematic of the shake table, not to scale: a BLDC motor (K_t = {kt} N·m/A) with an encoder "
        f"turns a lead screw (P_b = {pitch} m/rev) that moves the stage along two guide shafts on a base; the "
        f"stage carries a {load} kg load and an accelerometer, and the total moving mass is M_t = {mass} kg"))


def _sampler(ax, x, y, text):
    """A sampling switch on a horizontal line at (x, y), drawn as an open contact."""
    ax.add_patch(Rectangle((x - 0.25, y - 0.06), 0.5, 0.12, fc="white", ec="white", zorder=3))
    ax.plot([x - 0.25, x + 0.2], [y, y + 0.28], color="#333333", lw=1.0, zorder=4)
    ax.plot([x - 0.25], [y], "o", ms=3, color="#333333", zorder=4)
    ax.plot([x + 0.25], [y], "o", ms=3, mfc="white", color="#333333", zorder=4)
    ax.text(x, y - 0.18, text, ha="center", va="top", fontsize=8)


def fig4_block_diagram():
    """Fig. 4: the sampled PD loop with Coulomb friction, the d/dt → sgn → FF path and sensor noise.

    The controller (dashed box) runs at the sample rate: it reads the
    sampled measurement :math:`y_k`, and its current :math:`i_k` (PD plus
    feedforward) is held by a zero-order hold.  Friction acts inside the
    continuous plant, on the velocity :math:`\\dot x` obtained by
    differentiating the position.

    Returns
    -------
    matplotlib.figure.Figure
    """
    with figure_style():
        fig, ax = _canvas(15.6, 6.6, (12.5, 5.4))
        ax.set_title("Fig. 4 — sampled PD loop with Coulomb friction and the feedforward compensator")
        ax.add_patch(Rectangle((0.55, 2.2), 5.65, 3.55, fill=False, ls="--", ec="#555555"))
        ax.text(0.65, 5.6, "controller, sampled at $f_s$ ($T = 1/f_s$)", fontsize=8,
                style="italic", va="top")
        _arrow(ax, (0.0, 3.0), (1.62, 3.0), "$r_k$", offset=(-0.45, 0.05))
        _sum(ax, 1.8, 3.0, signs="+−")
        _arrow(ax, (1.98, 3.0), (2.55, 3.0), "$e_k$")
        _box(ax, 3.55, 3.0, 1.95, 0.85, "PD\n$K_P + K_D\\,(1 - z^{-1})/T$", fontsize=8)
        _arrow(ax, (4.53, 3.0), (5.62, 3.0), "$i_{PD}$")
        _sum(ax, 5.8, 3.0, signs="+ +")  # PD from the left, FF from above
        _arrow(ax, (5.98, 3.0), (6.85, 3.0), "$i_k$", offset=(0.12, 0.18))
        _box(ax, 7.35, 3.0, 1.0, 0.7, "ZOH", fontsize=9)
        _arrow(ax, (7.85, 3.0), (8.62, 3.0), "i(t)")
        _sum(ax, 8.8, 3.0, signs="+−")  # drive from the left, friction from below
        _arrow(ax, (8.98, 3.0), (9.65, 3.0))
        _box(ax, 10.5, 3.0, 1.7, 0.8, "$\\dfrac{1}{K_f s^2}$ (Eq. 9)")
        _arrow(ax, (11.35, 3.0), (13.22, 3.0), "x")
        _sum(ax, 13.4, 3.0, signs="+ +")  # x from the left, noise from above
        _arrow(ax, (13.4, 4.3), (13.4, 3.18), "noise n", offset=(0.6, 0.2))
        _arrow(ax, (13.58, 3.0), (15.5, 3.0), "y")
        # measurement: sampled, fed back
        ax.plot([14.8, 14.8, 1.8], [3.0, 0.5, 0.5], color="#333333", lw=1.0)
        _arrow(ax, (1.8, 0.5), (1.8, 2.82))
        _sampler(ax, 4.0, 0.5, "sampler: $y_k = y(kT)$")
        # friction: x -> d/dt -> xdot -> F_c sgn -> junction
        ax.plot([12.6, 12.6], [3.0, 1.5], color="#333333", lw=1.0)
        _arrow(ax, (12.6, 1.5), (12.4, 1.5))
        _box(ax, 12.0, 1.5, 0.8, 0.6, "d/dt")
        _arrow(ax, (11.6, 1.5), (11.3, 1.5), "$\\dot x$", offset=(0, 0.05))
        _box(ax, 10.2, 1.5, 2.2, 0.85, "$F_c\\,\\mathrm{sgn}(\\dot x)$ Coulomb\n"
             "(stuck while $|i| \\leq F_c$)", COLORS["nonlinear"], fontsize=8)
        ax.plot([9.1, 8.8], [1.5, 1.5], color="#333333", lw=1.0)
        _arrow(ax, (8.8, 1.5), (8.8, 2.82))
        ax.text(8.65, 2.2, "F", fontsize=8, ha="right")
        # feedforward on the reference
        ax.plot([0.9, 0.9], [3.0, 4.8], color="#333333", lw=1.0)
        _arrow(ax, (0.9, 4.8), (1.75, 4.8))
        _box(ax, 2.25, 4.8, 1.0, 0.6, "d/dt")
        _arrow(ax, (2.75, 4.8), (3.35, 4.8), "$\\dot r_k$", offset=(0, 0.05))
        _box(ax, 3.8, 4.8, 0.9, 0.6, "sgn", COLORS["nonlinear"])
        _arrow(ax, (4.25, 4.8), (4.75, 4.8))
        _box(ax, 5.15, 4.8, 0.8, 0.6, "FF")
        ax.plot([5.55, 5.8], [4.8, 4.8], color="#333333", lw=1.0)
        _arrow(ax, (5.8, 4.8), (5.8, 3.18))
        ax.text(5.92, 4.0, "$u_{FF}$", fontsize=8)
    return set_alt_text(fig, (
        "Fig. 4 block diagram of the sampled loop: the controller, sampled at f_s, subtracts the sampled "
        "measurement y_k from the reference r_k, applies PD K_P + K_D(1 − z⁻¹)/T and adds the feedforward "
        "FF·sgn(ṙ_k); a zero-order hold drives the plant 1/(K_f s²) (Eq. 9), from whose current Coulomb "
        "friction F_c sgn(ẋ) is subtracted (stuck while |i| ≤ F_c), and sensor noise n adds to the "
        "position x to give y"))
