#!/usr/bin/env python3
"""scripts/check_function_size.py on small sources whose function lengths are known."""
import subprocess
import sys
import tempfile
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "check_function_size.py"


def body(n: int) -> str:
    return "".join(f"  x += {k};\n" for k in range(n))


# (source, names expected over a limit of 10 lines)
CASES = [
    ("int f(int x) {\n" + body(20) + "  return x;\n}\n", ["f"]),
    ("int f(int x) {\n" + body(5) + "  return x;\n}\n", []),
    # A member function, qualifiers, a trailing return type.
    ("struct A {\n  auto g() const noexcept -> int {\n" + body(12) + "  }\n};\n", ["g"]),
    # A constructor with an initializer list, out of class.
    ("A::A(int a) : a_(a), b_{a}, c_(a, 2) {\n" + body(12) + "}\n", ["A::A"]),
    # Blocks and lambdas inside a function are part of it, not functions of their own.
    ("void h() {\n  auto l = [](int x) {\n" + body(4) + "  };\n  if (true) {\n" + body(4)
     + "  }\n}\n", ["h"]),
    # Braces in comments, strings, raw strings and characters do not count.
    ('void k() {\n  // }\n  const char* s = "}}";\n  char c = \'}\';\n'
     '  const char* r = R"(}\n}\n)";\n' + body(8) + "}\n", ["k"]),
    # Namespaces, classes, enums and initializers are not functions.
    ("namespace n {\nenum class E : int { a, b };\nconst int v[] = {\n" + body(0)
     + "1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};\nstruct S {\n"
     + "".join(f"  int m{k} = {k};\n" for k in range(12)) + "};\n}  // namespace n\n", []),
    # A macro-defined test body counts like a function.
    ("TEST(Suite, Name) {\n" + body(15) + "}\n", ["TEST"]),
]


def main() -> int:
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        for k, (src, want) in enumerate(CASES):
            f = Path(tmp) / f"case{k}.cpp"
            f.write_text(src)
            r = subprocess.run([sys.executable, str(SCRIPT), "--max", "10", str(f)],
                               capture_output=True, text=True, check=False)
            got = [line.split(": ")[1].split(" is ")[0] for line in r.stdout.splitlines()
                   if " is " in line and "lines (limit" in line]
            rc_ok = r.returncode == (1 if want else 0)
            if got != want or not rc_ok:
                print(f"case {k}: expected {want} (exit {1 if want else 0}), got {got} "
                      f"(exit {r.returncode})\n{r.stdout}{r.stderr}")
                failures += 1
    print(f"check_function_size_test: {len(CASES)} cases, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
