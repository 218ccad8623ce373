"""The goldens' JSON layout, shared by the scripts that write golden scenes
(make-golden-features.py, make-golden-hard.py): arrays of scalars (and short arrays of such
arrays) on one line, everything else one entry a line."""
import json
from fractions import Fraction


def fmt(v, indent=0, ensure_ascii=True):
    """`v` as JSON text; a Fraction as its float; NaN refused (scenes spell it "nan")."""
    pad = " " * indent

    def sub(x, i=0):
        return fmt(x, i, ensure_ascii)

    if isinstance(v, dict):
        if not v:
            return "{}"
        items = [pad + " " + json.dumps(k, ensure_ascii=ensure_ascii) + ": " + sub(x, indent + 1) for k, x in v.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(v, list):
        if all(not isinstance(x, (list, dict)) for x in v):
            return "[" + ", ".join(sub(x) for x in v) + "]"
        if all(isinstance(x, list) and all(not isinstance(y, (list, dict)) for y in x) for x in v):
            line = "[" + ", ".join(sub(x) for x in v) + "]"
            if len(line) <= 100:
                return line
            return "[\n" + ",\n".join(pad + " " + sub(x) for x in v) + "\n" + pad + "]"
        return "[\n" + ",\n".join(pad + " " + sub(x, indent + 1) for x in v) + "\n" + pad + "]"
    if isinstance(v, Fraction):
        return sub(float(v))
    if isinstance(v, float):
        if v != v:
            raise ValueError("NaN: write it as the string \"nan\"")
        if v == int(v) and abs(v) < 1e15:
            return str(int(v))
        return repr(v)
    return json.dumps(v, ensure_ascii=ensure_ascii)
