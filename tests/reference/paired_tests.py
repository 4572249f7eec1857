#!/usr/bin/python3
"""Golden values for tests/test_statistics.cpp, computed by SciPy.

Run as `/usr/bin/python3 tests/reference/paired_tests.py` (Debian 12's python3-scipy; the
statistics code promises to match that version's defaults). It prints a C++ fragment -- the
datasets and SciPy's answers -- that is pasted verbatim into the test, so the data in the test
cannot drift from the data SciPy saw.

SciPy 1.10's t.ppf (special.stdtrit, a CDFLIB root search) is only good to a few 1e-9
relative -- stdtr(39, stdtrit(39, 0.975)) is 0.974999999552 -- while the C++ side uses Boost's
quantile, correct to rounding. So the script also prints the quantile from mpmath (40 digits;
Debian's python3-mpmath, installed here alongside python3-sympy -- apt-get it if missing) and
the CI built from it; the test holds the C++ CI to that tightly and to SciPy's CI only within
SciPy's own quantile error.

The datasets are written out in this file (not drawn here) so the output does not depend on
NumPy's RNG.
Each one is chosen to reach a distinct branch of scipy.stats.wilcoxon's method='auto':
  exact8       8 pairs, distinct non-zero |d|            -> exact null distribution
  ties10       10 pairs, tied |d|, no zero difference    -> still "exact": SciPy 1.10 only
               leaves the exact path for zeros, and truncates the half-integer rank sum
  zero_ties12  12 pairs, tied |d| and one zero           -> normal approximation, tie correction
  corn15       Darwin's corn data from SciPy's docstring -> exact, published p 0.041259765625
  n30          30 pairs, a few |d| tied in binary64      -> exact, truncated half-integer W+
  n60          60 pairs, one zero difference             -> normal approximation (n > 50)
  large40      40 pairs, every d > 0, big effect         -> p < 1e-10 for both tests
"""
import textwrap
import warnings

import mpmath
import numpy as np
import scipy
from scipy import stats

DATASETS = {
    "exact8": (
        [12.1, 9.8, 14.3, 11.0, 10.6, 13.9, 8.7, 12.4],
        [11.4, 10.3, 12.1, 10.2, 10.9, 12.0, 9.6, 11.1],
    ),
    "ties10": (
        [3, 5, 2, 6, 4, 7, 5, 3, 6, 4],
        [1, 4, 3, 3, 2, 5, 6, 1, 2, 5],
    ),
    "zero_ties12": (
        [7, 5, 9, 6, 8, 4, 7, 6, 10, 5, 8, 6],
        [5, 5, 6, 7, 6, 5, 4, 4, 7, 6, 5, 8],
    ),
    "corn15": (
        [6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75],
        [0] * 15,
    ),
    "n30": (
        [
            9.58,
            8.96,
            10.3,
            6.42,
            10.57,
            9.36,
            8.55,
            10.2,
            6.1,
            9.68,
            8.54,
            10.82,
            10.88,
            8.14,
            8.13,
            7.06,
            8.42,
            10.64,
            11.71,
            10.46,
            10.07,
            8.27,
            10.39,
            8.37,
            10.48,
            9.59,
            11.71,
            10.4,
            12.74,
            9.18,
        ],
        [
            11.31,
            9.9,
            13.44,
            4.08,
            12.48,
            8.42,
            7.85,
            10.77,
            4.43,
            8.49,
            8.38,
            10.94,
            8.62,
            7.43,
            8.51,
            7.46,
            8.03,
            11.23,
            11.54,
            12.82,
            9.46,
            8.96,
            10.26,
            10.25,
            9.62,
            11.5,
            10.52,
            8.95,
            12.52,
            9.92,
        ],
    ),
    "n60": (
        [
            3.48,
            4.5,
            5.0,
            4.96,
            5.88,
            5.78,
            5.33,
            5.91,
            5.94,
            3.89,
            7.19,
            4.95,
            4.39,
            5.6,
            4.51,
            5.63,
            3.8,
            5.73,
            3.74,
            5.38,
            4.79,
            4.5,
            5.15,
            4.42,
            4.23,
            5.39,
            6.93,
            4.0,
            6.16,
            6.08,
            3.88,
            5.19,
            5.52,
            4.09,
            6.08,
            5.88,
            6.7,
            5.39,
            5.95,
            6.81,
            5.2,
            4.5,
            3.55,
            5.29,
            3.73,
            6.1,
            5.15,
            5.81,
            5.16,
            6.24,
            4.54,
            5.05,
            6.4,
            3.74,
            5.19,
            5.98,
            3.94,
            4.3,
            3.75,
            6.18,
        ],
        [
            3.42,
            4.57,
            6.16,
            5.77,
            4.7,
            5.72,
            5.48,
            4.87,
            6.6,
            2.03,
            7.31,
            5.21,
            4.41,
            5.31,
            3.56,
            6.08,
            4.37,
            5.44,
            3.15,
            4.25,
            5.02,
            3.28,
            5.92,
            2.78,
            5.07,
            5.23,
            6.48,
            2.74,
            4.45,
            5.78,
            1.73,
            5.76,
            4.94,
            4.08,
            5.26,
            6.58,
            7.55,
            3.86,
            4.64,
            6.0,
            5.65,
            3.66,
            2.85,
            3.81,
            3.25,
            7.46,
            5.12,
            5.59,
            4.12,
            6.24,
            5.35,
            3.65,
            5.76,
            4.59,
            5.6,
            4.81,
            5.04,
            3.08,
            3.48,
            6.08,
        ],
    ),
    "large40": (
        [
            20.87,
            19.58,
            20.06,
            21.64,
            19.16,
            21.82,
            18.31,
            19.14,
            20.9,
            19.34,
            19.68,
            20.79,
            20.96,
            20.49,
            19.46,
            20.63,
            20.15,
            21.18,
            20.39,
            19.2,
            19.87,
            18.45,
            20.63,
            20.45,
            20.02,
            18.65,
            19.61,
            20.68,
            19.82,
            20.12,
            21.15,
            20.63,
            18.4,
            20.37,
            19.06,
            17.78,
            21.16,
            18.51,
            19.68,
            21.25,
        ],
        [
            17.52,
            16.61,
            17.5,
            18.49,
            16.19,
            18.41,
            15.12,
            15.78,
            18.65,
            16.77,
            16.6,
            17.61,
            18.27,
            17.84,
            16.47,
            17.57,
            16.17,
            18.37,
            17.12,
            17.06,
            16.92,
            15.61,
            18.27,
            17.94,
            17.34,
            16.04,
            17.56,
            17.84,
            16.87,
            17.27,
            17.74,
            17.72,
            15.35,
            17.39,
            16.0,
            15.31,
            18.3,
            14.61,
            16.52,
            18.33,
        ],
    ),
}


def t975_accurate(df):
    """0.975 quantile of Student's t by root-finding on its CDF in 40-digit arithmetic."""
    with mpmath.workdps(40):
        df = mpmath.mpf(df)
        half = mpmath.mpf(1) / 2

        def cdf(t):
            return 1 - mpmath.betainc(df / 2, half, 0, df / (df + t * t), regularized=True) / 2

        return float(mpmath.findroot(lambda t: cdf(t) - mpmath.mpf("0.975"), 2.0))


def g(x):
    return "%.17g" % x


def cxx_list(values):
    """A braced initializer wrapped to the repository's 100 columns."""
    body = ", ".join(repr(float(v)) for v in values)
    return "\n".join(
        textwrap.wrap(
            "{" + body + "},", width=100, initial_indent="     ", subsequent_indent="      "
        )
    )


def main():
    print("// Generated by `/usr/bin/python3 tests/reference/paired_tests.py` (repository root),")
    print(
        "// SciPy %s, NumPy %s, mpmath %s."
        % (scipy.__version__, np.__version__, mpmath.__version__)
    )
    print("const Golden kGolden[] = {")
    for name, (a, b) in DATASETS.items():
        a = np.asarray(a, dtype=np.float64)
        b = np.asarray(b, dtype=np.float64)
        d = a - b
        n = len(d)
        tt = stats.ttest_rel(a, b)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            w = stats.wilcoxon(a, b)
        exact = n <= 50 and not np.any(d == 0)
        mean = np.mean(d)
        sd = np.std(d, ddof=1)
        q = stats.t.ppf(0.975, n - 1)
        half = q * sd / np.sqrt(n)
        q_acc = t975_accurate(n - 1)
        half_acc = q_acc * sd / np.sqrt(n)
        note = "the exact null distribution" if exact else "the normal approximation"
        print(
            "    // %s: %d pairs, %d zero differences, %d distinct |d|;"
            % (name, n, int(np.sum(d == 0)), len(np.unique(np.abs(d))))
        )
        print("    // Wilcoxon p by %s." % note)
        for c in caught:
            print(
                "\n".join(
                    textwrap.wrap(
                        "SciPy warned: " + str(c.message).rstrip("."),
                        width=100,
                        initial_indent="    // ",
                        subsequent_indent="    // ",
                    )
                )
            )
        print('    {"%s",' % name)
        print(cxx_list(a))
        print(cxx_list(b))
        print("     /*mean*/ %s, /*sd*/ %s, /*t975*/ %s," % (g(mean), g(sd), g(q)))
        print("     /*ci*/ %s, %s," % (g(mean - half), g(mean + half)))
        print("     /*t975_accurate*/ %s," % g(q_acc))
        print("     /*ci_accurate*/ %s, %s," % (g(mean - half_acc), g(mean + half_acc)))
        print("     /*t*/ %s, /*p_t*/ %s," % (g(tt.statistic), g(tt.pvalue)))
        print("     /*w*/ %s, /*p_w*/ %s}," % (g(w.statistic), g(w.pvalue)))
    print("};")


if __name__ == "__main__":
    main()
