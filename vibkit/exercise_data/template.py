"""``vibkit-exercises new exNN_topic``: a new exercise's data module and solved notebook.

The template is a complete small exercise (the stiffness matrix and the natural frequencies
of a fixed-free two-mass chain) with everything the tests of the exercises ask for: given
data with personal numbers (``draw``, ``well_posed``), two parts with two recognised mistakes
each, flagged calls, a solved notebook with placeholders, check cells and hidden tests against
a closed form.  Edit both files into the exercise you want; ``CONTRIBUTING.md`` has the recipe.
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

from ..errors import ParameterError
from .nbgrader_course import annotate

__all__ = ["create", "module_text", "notebook"]

_NAME = re.compile(r"ex(\d\d)([a-z]?)_([a-z0-9_]+)")

_MODULE = '''"""Exercise {num}: {title} (created by vibkit-exercises new; edit freely).

Given system (fixed-free)::

    |--k1--[m1]--k2--[m2]

Expected answers come from :func:`vibkit.chain` and :func:`vibkit.modes`; the notebook's hidden
tests compare them with the closed form of the 2x2 frequency equation.
"""

from __future__ import annotations

import numpy as np

from .parts import Part
from .variants import Given, cache, spread

EXERCISE = "{ex}"
GIVEN = Given(EXERCISE, {{"masses": (2.0, 1.0),          # kg
                         "springs": (1000.0, 500.0)}})  # N/m, k1 (wall), k2


@cache
def _system():
    import vibkit as vk

    return vk.chain(GIVEN["masses"], GIVEN["springs"])


def _k_mistakes():
    k1, k2 = GIVEN["springs"]
    return [
        (np.array([[k2, -k2], [-k2, k2]]),
         "K[0, 0] holds every spring on mass 1: the wall spring k1 too, K[0, 0] = k1 + k2"),
        (np.diag([k1 + k2, k2]),
         "the off-diagonal entries are missing: spring k2 couples the masses, K[0, 1] = K[1, 0] = -k2"),
    ]


def _omega_mistakes():
    import vibkit as vk

    w = vk.modes(_system()).omega
    return [
        (np.sort(np.sqrt(np.asarray(GIVEN["springs"]) / np.asarray(GIVEN["masses"]))),
         "sqrt(k_i / m_i) are the frequencies of each mass on its own spring; the chain couples "
         "them: solve det(K - omega^2 M) = 0"),
        (w[::-1], "the values are right but not in ascending order: sort them (np.sort)"),
    ]


PARTS = [
    Part(f"{{EXERCISE}}.K", "stiffness matrix K [N/m]", "array",
         expected=lambda: _system().K, symbol="K", unit="N/m", mistakes=_k_mistakes,
         hint="Free-body diagram of each mass: K[i, i] sums its springs, K[i, i+1] = -k_(i+1).",
         flagged=("vibkit.chain",)),
    Part(f"{{EXERCISE}}.omega", "natural frequencies omega [rad/s], ascending", "frequencies",
         expected=lambda: __import__("vibkit").modes(_system()).omega, symbol="omega",
         unit="rad/s", mistakes=_omega_mistakes, points=2.0,
         hint="omega^2 are the eigenvalues of M^-1 K (scipy.linalg.eigh(K, M)).",
         hints=("det(K - omega^2 M) = 0 is a quadratic in omega^2 for two masses.",),
         flagged=("vibkit.modes",)),
]


def draw(pick):
    """A variant: masses 0.5-3 kg, springs 200-2000 N/m."""
    return {{"masses": (pick(0.5, 3.0, 0.1), pick(0.5, 3.0, 0.1)),
            "springs": (pick(200.0, 2000.0, 50.0), pick(200.0, 2000.0, 50.0))}}


def well_posed(g):
    """Masses and springs 15 % apart; the two frequencies too."""
    import vibkit as vk

    if spread(g["masses"]) < 0.15 or spread(g["springs"]) < 0.15:
        return "two masses or two springs within 15 %"
    if spread(vk.modes(_system()).omega) < 0.15:
        return "the two frequencies within 15 %"
    return None
'''


def _md(text: str) -> dict:
    return {"cell_type": "markdown", "metadata": {}, "source": text}


def _code(text: str) -> dict:
    return {"cell_type": "code", "metadata": {}, "execution_count": None, "outputs": [], "source": text}


def notebook(ex: str, num: str, title: str) -> dict:
    """The solved notebook of the template (cells, placeholders, checks, hidden tests)."""
    cells = [
        _md(f"# Exercise {num} — {title}\n\nA two-mass chain, fixed at the left and free at the right: "
            "set up its stiffness matrix and find its natural frequencies."),
        _md("## Learning goals\n\n1. Place every spring in $K$.\n2. Solve $\\det(K - \\omega^2 M) = 0$ "
            "and report $\\omega$ in rad/s, ascending."),
        _md("## How to work on this sheet\n\nReplace each `...` with your answer (keep the variable "
            "name), run the cell, then run the **check cell** below it."),
        _code("import numpy as np\n\nimport vibkit as vk\nfrom vibkit import exercises as vx\n\n"
              f'np.set_printoptions(precision=6, suppress=True)\ndata = vx.given("{ex}")\n'
              'm1, m2 = data["masses"]      # kg\nk1, k2 = data["springs"]     # N/m (k1 ties mass 1 to the wall)\n'
              'M = np.diag([m1, m2])\nprint(f"m1, m2 = {m1:g}, {m2:g} kg;  k1, k2 = {k1:g}, {k2:g} N/m")'),
        _md("```\n|--k1--[m1]--k2--[m2]\n```\n\n### Part 1 — stiffness matrix\n\nWrite the 2x2 "
            "stiffness matrix `K` [N/m]."),
        _code("K = ...  # YOUR CODE HERE\n### BEGIN SOLUTION\nK = np.array([[k1 + k2, -k2],\n"
              "              [-k2, k2]])\n### END SOLUTION\nprint(K)"),
        _code(f'vx.check("{ex}.K", K)'),
        _md("### Part 2 — natural frequencies\n\nFind both natural frequencies `omega` [rad/s], "
            "in ascending order."),
        _code("omega = ...  # YOUR CODE HERE\n### BEGIN SOLUTION\n"
              "omega = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real))\n"
              '### END SOLUTION\nprint("omega =", omega, "rad/s")'),
        _code(f'vx.check("{ex}.omega", omega)'),
        _md("## Try changing\n\n- Make $k_2$ very stiff: what do the two frequencies approach?"),
        _md("## Summary\n\n- $K_{ii}$ sums the springs on mass $i$; $K_{i,i+1} = -k_{i+1}$.\n"
            "- The frequencies of the chain are not those of the masses on their own springs."),
        _md("## Checks"),
        _code(f'report = vx.check_all({{"{ex}.K": K, "{ex}.omega": omega}})\nprint(report)\n'
              "### BEGIN HIDDEN TESTS\nassert report.correct\n"
              "# closed form: omega^2 solves m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2 + k1 k2 = 0\n"
              "a, b, c = m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2\n"
              "w2 = np.sort([(-b - np.sqrt(b * b - 4 * a * c)) / (2 * a), (-b + np.sqrt(b * b - 4 * a * c)) / (2 * a)])\n"
              "assert np.allclose(omega, np.sqrt(w2), rtol=1e-12)\n### END HIDDEN TESTS"),
    ]
    for i, cell in enumerate(cells):
        cell["id"] = hashlib.sha256(f"{ex}:{i}".encode()).hexdigest()[:8]
        lines = cell["source"].split("\n")
        cell["source"] = [x + "\n" for x in lines[:-1]] + [lines[-1]]
    return {"cells": cells, "nbformat": 4, "nbformat_minor": 5,
            "metadata": {"kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
                         "language_info": {"name": "python"}}}


def module_text(ex: str, num: str, title: str) -> str:
    """The data module of the template."""
    return _MODULE.format(ex=ex, num=num, title=title)


def create(name: str, root=".") -> list:
    """Write ``vibkit/exercise_data/<name>.py`` and ``exercises/<NN>_<topic>.ipynb`` under
    ``root`` (a vibkit checkout); refuses to overwrite or to reuse an exercise number."""
    m = _NAME.fullmatch(name) if isinstance(name, str) else None
    if m is None:
        raise ParameterError(f"name must look like ex14_beam_statics (ex, two digits, an optional "
                             f"letter, _, lower-case words); got {name!r}")
    root = Path(root)
    data_dir, nb_dir = root / "vibkit" / "exercise_data", root / "exercises"
    if not data_dir.is_dir():
        raise ParameterError(f"root must be a vibkit checkout (with vibkit/exercise_data/); got {str(root)!r}")
    ex = f"ex{m.group(1)}{m.group(2)}"
    taken = sorted(p.name for p in data_dir.glob(f"{ex}_*.py"))
    if taken:
        raise ParameterError(f"exercise {ex} exists already ({', '.join(taken)}); choose another number")
    num, topic = m.group(1) + m.group(2), m.group(3)
    title = topic.replace("_", " ").capitalize()
    mod = data_dir / f"{name}.py"
    nb = nb_dir / f"{num}_{topic}.ipynb"
    if nb.exists():
        raise ParameterError(f"{nb} exists already")
    nb_dir.mkdir(exist_ok=True)
    text = module_text(ex, num, title)
    annotated = annotate(notebook(ex, num, title), name=nb.name, parts=_parts_of(text, name))
    mod.write_text(text, encoding="utf-8")
    nb.write_text(json.dumps(annotated, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    return [mod, nb]


def _parts_of(text: str, name: str) -> dict:
    """``{id: Part}`` of a data module's source (run in a module of its own, not registered):
    the template's notebook gets its nbgrader metadata from the parts it is written with."""
    import types

    mod = types.ModuleType(f"vibkit.exercise_data.{name}")
    mod.__package__ = "vibkit.exercise_data"
    exec(compile(text, f"{name}.py", "exec"), mod.__dict__)      # noqa: S102 - our own template
    return {part.id: part for part in mod.PARTS}
