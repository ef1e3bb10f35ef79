"""The ``vibkit-exercises`` command line: student versions, grading, nbgrader metadata and course,
a new exercise, the list."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="vibkit-exercises", description="vibkit homework tools")
    sub = parser.add_subparsers(dest="command", required=True)
    st = sub.add_parser("student", help="write student versions (solutions stripped, outputs cleared)")
    st.add_argument("notebooks", nargs="+", type=Path, help="solved .ipynb files")
    st.add_argument("-o", "--out", type=Path, required=True, help="output folder")
    st.add_argument("--roster", type=Path, help="CSV with one student id per row: one folder of "
                    "notebooks with personal numbers per student (OUT/<id>/)")
    st.add_argument("--self-study", action="store_true", help="the self-study version (progressive "
                    "hints, worked solutions after failed checks); not with --roster")
    st.add_argument("--force", action="store_true", help="replace existing files in the output folder")
    gr = sub.add_parser("grade", help="grade submissions (SUBMISSIONS/<id>/*.ipynb or <id>.ipynb)")
    gr.add_argument("submissions", type=Path)
    gr.add_argument("-o", "--out", type=Path, required=True, help="grades CSV to write")
    gr.add_argument("--feedback", type=Path, help="folder for the HTML feedback pages "
                    "(default: next to the CSV, <name>_feedback/)")
    gr.add_argument("--timeout", type=float, default=None, help="time limit per notebook [s] "
                    "(default 120)")
    gr.add_argument("--jobs", type=int, default=1, help="notebooks graded in parallel")
    gr.add_argument("--quiet", action="store_true", help="no progress bar")
    nw = sub.add_parser("new", help="create a new exercise: data module and notebook from a template")
    nw.add_argument("name", help="exNN_topic, e.g. ex14_beam_statics")
    nw.add_argument("--root", type=Path, default=Path("."), help="repository root (default: .)")
    na = sub.add_parser("nbgrader-annotate", help="give solved exercise notebooks nbgrader cell "
                        "metadata and hidden tests, in place (idempotent)")
    na.add_argument("notebooks", nargs="+", type=Path, help="solved .ipynb files")
    na.add_argument("--check", action="store_true", help="write nothing; exit 1 if a notebook "
                    "would change")
    nc = sub.add_parser("nbgrader-course", help="write an nbgrader course: nbgrader_config.py and "
                        "source/<assignment>/ with the annotated notebooks")
    nc.add_argument("folder", type=Path, help="course folder (run nbgrader there)")
    nc.add_argument("notebooks", nargs="+", type=Path, help="solved .ipynb files")
    nc.add_argument("--assignment", help="one assignment for all notebooks (default: one per "
                    "exercise, named by its id, e.g. ex02)")
    nc.add_argument("--course-id", default="vibkit", help="nbgrader course id (default vibkit)")
    nc.add_argument("--timeout", type=float, default=120.0, help="nbgrader's time limit per cell [s]")
    nc.add_argument("--force", action="store_true", help="replace existing files")
    sub.add_parser("list", help="list every checkable part")
    return parser


def _nbgrader(args) -> int:
    from .nbgrader_course import annotate_file, write_course

    try:
        if args.command == "nbgrader-course":
            for p in write_course(args.folder, args.notebooks, assignment=args.assignment,
                                  course=args.course_id, timeout=args.timeout, overwrite=args.force):
                print(f"wrote {p}")
            return 0
        changed = [nb for nb in args.notebooks if annotate_file(nb, check=args.check)]
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    for nb in changed:
        print(f"{'would change' if args.check else 'annotated'} {nb}")
    return 1 if (args.check and changed) else 0


def _student(args) -> int:
    from ..exercises import make_student_version
    from .student import read_roster

    if args.roster is not None and args.self_study:
        print("error: --self-study and --roster exclude each other (graded variants carry no "
              "solutions)", file=sys.stderr)
        return 1
    try:
        ids = read_roster(args.roster) if args.roster is not None else [None]
        for sid in ids:
            out = args.out if sid is None else args.out / sid
            for nb in args.notebooks:
                dest = make_student_version(nb, out, overwrite=args.force, student=sid,
                                            self_study=args.self_study)
                if sid is None:
                    print(f"wrote {dest}")
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    if args.roster is not None:
        print(f"wrote {len(ids) * len(args.notebooks)} notebooks for {len(ids)} students into {args.out}")
    return 0


def _grade(args) -> int:
    from .grading import TIMEOUT, grade, write_csv, write_feedback

    try:
        results = grade(args.submissions, timeout=args.timeout or TIMEOUT, jobs=args.jobs,
                        progress=None if args.quiet else sys.stderr)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    write_csv(results, args.out)
    folder = args.feedback or args.out.with_name(args.out.stem + "_feedback")
    for r in results:
        write_feedback(r, folder)
    print(f"wrote {args.out} ({len(results)} students) and {len(results)} feedback pages in {folder}")
    return 0


def main(argv=None) -> int:
    """Entry point of ``vibkit-exercises`` (and ``python -m vibkit.exercises``)."""
    args = _parser().parse_args(argv)
    if args.command == "list":
        from ..exercises import describe, exercise_ids

        for i in exercise_ids():
            print(f"{i:<20} {describe(i)}")
        return 0
    if args.command == "grade":
        return _grade(args)
    if args.command.startswith("nbgrader-"):
        return _nbgrader(args)
    if args.command == "new":
        from .template import create

        try:
            paths = create(args.name, args.root)
        except ValueError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 1
        for p in paths:
            print(f"wrote {p}")
        return 0
    return _student(args)
