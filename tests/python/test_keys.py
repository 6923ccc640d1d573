"""keys() lists what `julia4d keys` lists: the same keys, in order, with the same defaults and docs."""

import math
import unittest

import julia4d
from common import cli


def cli_keys():
    rows = []
    for line in cli("keys").stdout.splitlines():
        if not line.startswith("| `"):
            continue
        cells = [c.strip() for c in line.strip("|").split(" | ")]
        if len(cells) == 3 and "." in cells[0]:
            rows.append([c.strip("`") for c in cells[:2]] + [cells[2]])
    return rows


def as_numbers(text):
    return [float(x) for x in text.strip("[]").split(",")]


class KeysTest(unittest.TestCase):
    def test_keys_agree_with_the_cli(self):
        mine = julia4d.keys()
        theirs = cli_keys()
        self.assertGreater(len(theirs), 50)
        self.assertEqual([k["name"] for k in mine], [r[0] for r in theirs])
        scene = julia4d.Scene()
        for k, (name, default, doc) in zip(mine, theirs):
            self.assertTrue(doc.startswith(k["doc"]), name)
            self.assertEqual(scene[name], k["default"], name)
            t = k["type"]
            if t == "enum":
                self.assertEqual(k["default"], default, name)
                self.assertIn(default, k["choices"])
                self.assertEqual(doc, k["doc"] + ":" + "".join(f" `{c}`" for c in k["choices"]))
            elif default == "auto":
                self.assertEqual(t, "number_or_auto")
                self.assertIsNone(k["default"])
            elif t in ("vector2", "vector3", "vector4"):
                self.assertEqual(len(k["components"]), int(t[-1]))
                self.assertEqual(k["default"], as_numbers(default), name)
            else:
                self.assertIn(t, ("number", "integer", "number_or_auto"))
                value = as_numbers(default)[0]
                self.assertEqual(k["default"], value, name)
                if t == "integer":
                    self.assertIsInstance(k["default"], int)
                else:
                    self.assertIsInstance(k["default"], float)
                    self.assertTrue(math.isfinite(value))


    def test_ranges_are_the_checks(self):
        # Each ranged key at each finite end of its interval, just inside an open end, and just
        # past either end: validateScene() must take and refuse exactly those values.
        inf = math.inf
        ranged = 0
        for k in julia4d.keys():
            r = k["range"]
            if r is None:
                continue
            ranged += 1
            integer = k["type"] == "integer"
            width = {"vector2": 2, "vector3": 3, "vector4": 4}.get(k["type"], 1)

            def attempt(v):
                s = julia4d.Scene()
                value = [v] * width if width > 1 else (int(v) if integer else v)
                try:
                    s.set(k["name"], value)
                    return None
                except julia4d.InputError as e:
                    return e

            for end, exclusive, outward in ((r["min"], r["min_exclusive"], -1), (r["max"], r["max_exclusive"], 1)):
                if math.isinf(end):
                    continue
                if integer:
                    past, inside = end + outward, end - outward
                else:
                    past = math.nextafter(end, outward * inf)
                    inside = math.nextafter(end, -outward * inf)
                    if abs(past) < 1e-300:
                        past = outward * 1e-9
                    if abs(inside) < 1e-300:
                        inside = -outward * 1e-9
                e = attempt(past)
                self.assertIsNotNone(e, f"{k['name']} = {past} was taken")
                self.assertEqual(e.key, k["name"])
                if exclusive:
                    e = attempt(end)
                    self.assertIsNotNone(e, f"{k['name']} = {end} was taken")
                    self.assertEqual(e.key, k["name"])
                    self.assertIsNone(attempt(inside), f"{k['name']} = {inside}")
                else:
                    self.assertIsNone(attempt(end), f"{k['name']} = {end}")
        self.assertGreater(ranged, 40)


if __name__ == "__main__":
    unittest.main()
