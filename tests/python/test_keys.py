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
            elif t in ("vector3", "vector4"):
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


if __name__ == "__main__":
    unittest.main()
