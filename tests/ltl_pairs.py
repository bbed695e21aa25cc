"""A small generated LTL corpus the seq2seq tests train on in seconds: two patterns over three room colours."""

COLOURS = {"red": "R", "green": "C", "blue": "B"}


def colour_pairs(repeat: int = 4) -> tuple[list[str], list[str]]:
    """"go to A but avoid B" and "go to A then B" for every pair of colours, ``repeat`` times, with formulas."""
    commands, formulas = [], []
    for a, pa in COLOURS.items():
        for b, pb in COLOURS.items():
            if a != b:
                commands += [f"go to the {a} room but avoid the {b} room", f"go to the {a} room then the {b} room"]
                formulas += [f"& F {pa} G ! {pb}", f"F & {pa} F {pb}"]
    return commands * repeat, formulas * repeat
