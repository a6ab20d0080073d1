"""The paper-versus-ours table (:func:`reproduce`) and the Markdown tables the book prints."""

from __future__ import annotations

from shaketable_lab.model.control_design import design_pd
from shaketable_lab.model.plant import PAPER_PLANT, PlantParameters
from shaketable_lab.reproduction.comparison import compare_compensation
from shaketable_lab.reproduction.conventions import ff_conventions
from shaketable_lab.reproduction.paper import PAPER, PAPER_NOISE_M

__all__ = ["reproduce", "markdown_table"]


def reproduce(*, noise_m: float = PAPER_NOISE_M, seed: int = 2019, with_conventions: bool = True):
    """Run the paper's pipeline and compare every number it states with ours.

    Parameters
    ----------
    noise_m : float
        Sensor noise amplitude, m (default :data:`~shaketable_lab.reproduction.paper.PAPER_NOISE_M`).
    seed : int
        Noise seed.
    with_conventions : bool
        Name the closest FF* convention in the table (closed form only).

    Returns
    -------
    rows : list of dict
        Keys ``quantity``, ``paper``, ``ours``, ``status``, ``note``.
    comparison : CompensationComparison
        The runs behind the table (for the figures).
    """
    plant = PAPER_PLANT
    gains = design_pd(PAPER["zeta"], PAPER["f_n_hz"], plant)
    cmp = compare_compensation(noise_m=noise_m, seed=seed)
    m_off, m_on = cmp.uncompensated.metrics(), cmp.compensated.metrics()

    def close(a, b, tol):
        return "reproduced" if abs(a - b) <= tol else "differs"

    best_conv = None
    if with_conventions:
        conv = ff_conventions(PAPER["F_c"], simulate_each=False)
        best_conv = min(conv, key=lambda c: abs(c.ff_predicted - PAPER["ff_opt"]))
    rows = [
        dict(quantity="M_t (kg)", paper=15.0, ours=plant.total_mass_kg, status="reproduced",
             note="input"),
        dict(quantity="load (kg)", paper=7.26, ours=plant.load_mass_kg, status="reproduced",
             note="input, part of M_t"),
        dict(quantity="P_b (m/rev)", paper=0.0127, ours=plant.screw_pitch_m_per_rev,
             status="reproduced", note="input"),
        dict(quantity="K_t (N·m/A)", paper=0.360, ours=plant.torque_constant_nm_per_a,
             status="reproduced", note="input"),
        dict(quantity="K_f (A·s²/m)", paper=None, ours=plant.K_f, status="derived",
             note="Eq. 10 as printed; with the physical 2π: "
                  f"{PlantParameters(lead_screw_2pi=True).K_f:.4f}"),
        dict(quantity="zeta", paper=0.75, ours=gains.zeta, status="reproduced", note="input"),
        dict(quantity="f_n (Hz)", paper=15.0, ours=gains.f_n_hz, status="reproduced", note="input"),
        dict(quantity="K_P (A/m)", paper=4700.4, ours=gains.K_P, status=close(gains.K_P, 4700.4, 0.1),
             note="K_f ω_n² (pole placement)"),
        dict(quantity="K_D (A·s/m)", paper=74.8, ours=gains.K_D, status=close(gains.K_D, 74.8, 0.1),
             note="2 ζ ω_n K_f"),
        dict(quantity="F_c (A)", paper=2.0, ours=2.0, status="reproduced", note="input"),
        dict(quantity="amplitude (m)", paper=0.10, ours=cmp.uncompensated.settings.amplitude_m,
             status="reproduced", note="10 cm"),
        dict(quantity="FF*", paper=21.0, ours=cmp.tuning.ff_opt, status="not reproduced",
             note="consistent units give FF* = F_c; closest convention: "
                  + (f"{best_conv.name} → {best_conv.ff_predicted:.1f}" if best_conv else "n/a")
                  + "; the sign from the measured position gives about 21 at ±70–80 µm of noise "
                    "(ff_opt_versus_noise), but then the tracking error grows"),
        dict(quantity="harmonic suppression k>=2 (×)", paper=None, ours=cmp.suppression,
             status="shown", note="summed |Y_k|, FF = 0 over FF = FF* (paper: Fig. 5, no number)"),
        dict(quantity="RMS error (% of A)", paper=None,
             ours=f"{m_off.rms_error_percent:.3f} → {m_on.rms_error_percent:.3f}",
             status="shown", note="r − x over periods 2…10"),
        dict(quantity="peak error (% of A)", paper=None,
             ours=f"{m_off.max_error_percent:.3f} → {m_on.max_error_percent:.3f}",
             status="shown", note="r − x over periods 2…10"),
        dict(quantity="tracking improvement (% of A)", paper=1.0,
             ours=m_off.max_error_percent - m_on.max_error_percent,
             status="differs", note="peak error drop in percentage points of the amplitude; "
                                    f"RMS drop {m_off.rms_error_percent - m_on.rms_error_percent:.3f}; "
                                    "the paper does not define its 1 %"),
    ]
    return rows, cmp


def markdown_table(rows, columns=None) -> str:
    """A list of dicts as a Markdown table (for the book's reproduction chapter).

    Parameters
    ----------
    rows : list of dict
    columns : sequence of str or None
        Column order (default: the keys of the first row).
    """
    if not rows:
        return ""
    columns = list(rows[0]) if columns is None else list(columns)

    def cell(v):
        if v is None:
            return "—"
        if isinstance(v, float):
            return f"{v:.6g}"
        return str(v).replace("|", "\\|")

    lines = ["| " + " | ".join(cell(c) for c in columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(cell(r.get(c)) for c in columns) + " |" for r in rows]
    return "\n".join(lines)
