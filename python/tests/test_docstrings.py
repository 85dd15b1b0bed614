"""Every function and class the module exposes says what it does (help(skelgraph) is the
Python reference)."""

import inspect

import skelgraph

# pybind11 writes each callable's signature at the top of its __doc__ (for an overloaded
# one, "Overloaded function." and one numbered signature per overload); only text beyond
# those lines was written by a person.
SIGNATURE_LINE_MARKERS = ("(", "Overloaded function.")


def written_text(name, doc):
    if not doc:
        return ""
    lines = []
    for line in doc.strip().splitlines():
        bare = line.strip()
        numbered = bare.split(". ", 1)[1] if bare[:1].isdigit() and ". " in bare else bare
        if numbered.startswith(name + "(") or bare == SIGNATURE_LINE_MARKERS[1]:
            continue
        lines.append(bare)
    return "\n".join(lines).strip()


def public_members(owner):
    """(qualified name, short name, object) of owner's public members, and __init__."""
    for name, value in vars(owner).items():
        if name.startswith("_") and name != "__init__":
            continue
        yield f"{owner.__name__}.{name}", name, value


def undocumented():
    missing = []
    for qualified, name, value in public_members(skelgraph):
        if inspect.isclass(value):
            if not (value.__doc__ or "").strip():
                missing.append(qualified)
            if value.__module__ != "skelgraph":
                continue
            for member_name, short, member in public_members(value):
                target = member.fget if isinstance(member, property) else member
                doc = member.__doc__ if isinstance(member, property) else target.__doc__
                if isinstance(member, (staticmethod, classmethod)):
                    doc = member.__func__.__doc__
                if callable(target) or isinstance(member, (property, staticmethod)):
                    if not written_text(short, doc):
                        missing.append(f"{qualified}.{short}")
        elif callable(value):
            if not written_text(name, value.__doc__):
                missing.append(qualified)
    return missing


def test_every_exposed_function_and_class_has_a_docstring():
    assert undocumented() == []


def test_the_check_sees_a_missing_docstring():
    def bare(x):
        pass

    assert written_text("bare", bare.__doc__) == ""
    assert written_text("f", "f(x: int) -> int\n") == ""
    assert written_text("f", "f(*args)\nOverloaded function.\n\n1. f(x: int) -> int\n") == ""
    assert written_text("f", "f(x: int) -> int\n\nDoubles x.\n") == "Doubles x."
