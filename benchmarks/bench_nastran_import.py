"""Benchmark of the Nastran reader (nastran/): parse + typed cards + reference checks (read_deck) and the
conversion to model objects (deck_model) of the three shipped decks (tests/nastran/deck_files), and the same
for a large synthetic stick deck (a 2000-element CBAR line with 2000 CONM2 and a 50 x 40-box CAERO1, as the
exporter's finest seed deck has ~3000 boxes); the FrameModel assembly of the imported frame as a baseline;
then ``aeroelastic nastran``'s whole run of each shipped deck (read, every subcase trimmed or its flutter
solved, the tables) in one process after the imports (the issue's goal for HA144A: <= 0.5 s).
Wall times: median of 5 runs after a warm-up. Run (from the checkout's root):
PYTHONPATH=. python benchmarks/bench_nastran_import.py
"""
from pathlib import Path

from bench_timing import median_time
from aeroelastic_components.nastran.deck import deck_from_text, read_deck
from aeroelastic_components.nastran.deck_model import deck_model
from aeroelastic_components.structures.frame_model import FrameModel

DECKS = Path(__file__).resolve().parents[1] / "tests" / "nastran" / "deck_files"


def synthetic_deck(n_el=2000, nspan=50, nchord=40):
    lines = ["SOL 144", "CEND", "SPC = 1", "TRIM = 1", "BEGIN BULK"]
    for k in range(n_el + 1):
        lines.append(f"GRID,{k + 1},,0.,{0.01 * k:.6f},0.")
        lines.append(f"CONM2,{k + 1},{k + 1},0,1.0")
    for k in range(n_el):
        lines.append(f"CBAR,{k + 1},1,{k + 1},{k + 2},1.,0.,0.")
    lines += ["PBAR,1,1,0.01,1.-5,2.-5,3.-5", "MAT1,1,7.+10,2.7+10,,2700.", "SPC1,1,123456,1",
              f"CAERO1,100000,1,,{nspan},{nchord},,,1", f",0.,0.,0.,1.,0.,{0.01 * n_el:.3f},0.,1.",
              "PAERO1,1", f"SET1,1,1,THRU,{n_el + 1}",
              f"SPLINE2,200000,100000,100000,{100000 + nspan * nchord - 1},1,0.,1.,0", "AEROS,0,0,1.,40.,20.,1",
              "AESTAT,1,ANGLEA", "TRIM,1,0.5,1000.,ANGLEA,0.05", "ENDDATA"]
    return "\n".join(lines) + "\n"


def warm_median_time(fn, runs=5):
    """bench_timing.median_time of ``runs`` calls after one warm-up call."""
    fn()
    return median_time(fn, runs)


def main():
    rows = []
    cases = [(n, lambda n=n: (DECKS / n).read_text(encoding="latin-1")) for n in ("ha144a.dat", "aerobeam.bdf",
                                                                                    "pt145.bdf")]
    cases.append(("synthetic 2000 CBAR / 2000 boxes", synthetic_deck))
    for name, text_of in cases:
        text = text_of()
        deck = deck_from_text(text)
        t_read = warm_median_time(lambda: deck_from_text(text))
        t_model = warm_median_time(lambda: deck_model(deck))
        graph = deck_model(deck).graph
        t_frame = warm_median_time(lambda: FrameModel(graph), runs=3)
        rows.append((name, sum(deck.counts.values()), t_read, t_model, t_frame))
    print(f"{'deck':34s} {'cards':>6s} {'read_deck s':>12s} {'deck_model s':>13s} {'FrameModel s':>13s} "
          f"{'(read+model)/FrameModel':>24s}")
    for name, n, a, b, c in rows:
        print(f"{name:34s} {n:6d} {a:12.4f} {b:13.4f} {c:13.4f} {(a + b) / c:24.2f}")
    from aeroelastic_components.app.nastran_run import run_deck
    print()
    print(f"{'deck':34s} {'subcases':>9s} {'aeroelastic nastran run s':>26s}")
    for name in ("ha144a.dat", "aerobeam.bdf", "pt145.bdf"):
        r = run_deck(DECKS / name)
        print(f"{name:34s} {len(r['subcases']):9d} {warm_median_time(lambda: run_deck(DECKS / name)):26.4f}")


if __name__ == "__main__":
    main()
