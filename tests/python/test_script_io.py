"""scripts/script_io.py, which every script writes and refuses through: an output replaced whole
or not at all, a path that is not a regular file left alone, and the one-line refusal."""
import os
import subprocess
import sys
import tempfile
import unittest

REPOSITORY = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPOSITORY, "scripts"))
import script_io  # noqa: E402


class WriteReplacing(unittest.TestCase):
    def test_the_text_replaces_the_file_and_nothing_is_left_beside_it(self):
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "claims.md")
            script_io.write_text(path, "old\n")
            script_io.write_text(path, "new ✓\n")
            with open(path, encoding="utf-8") as f:
                self.assertEqual(f.read(), "new ✓\n")
            self.assertEqual(os.listdir(folder), ["claims.md"])
            umask = os.umask(0)
            os.umask(umask)
            self.assertEqual(os.stat(path).st_mode & 0o777, 0o666 & ~umask)  # not mkstemp's 0600

    def test_a_failed_write_leaves_the_old_file_whole(self):
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "fig4.png")
            script_io.write_text(path, "old")

            def half_then_fail(temporary):
                with open(temporary, "w") as f:
                    f.write("half")
                raise RuntimeError("drawing failed")

            with self.assertRaises(RuntimeError):
                script_io.write_replacing(path, half_then_fail)
            with open(path) as f:
                self.assertEqual(f.read(), "old")
            self.assertEqual(os.listdir(folder), ["fig4.png"])

    def test_a_path_that_is_not_a_regular_file_is_not_replaced(self):
        with tempfile.TemporaryDirectory() as folder:
            target = os.path.join(folder, "target")
            script_io.write_text(target, "theirs")
            link = os.path.join(folder, "link.md")
            os.symlink(target, link)
            os.mkdir(os.path.join(folder, "dir.md"))
            for path in (link, os.path.join(folder, "dir.md")):
                with self.subTest(path=path), self.assertRaises(script_io.InputError) as refused:
                    script_io.write_text(path, "ours")
                self.assertEqual(
                    str(refused.exception),
                    f"{path}: exists and is not a regular file; not replacing it",
                )
            with open(target) as f:
                self.assertEqual(f.read(), "theirs")
            self.assertEqual(sorted(os.listdir(folder)), ["dir.md", "link.md", "target"])

    def test_a_folder_that_cannot_be_written_is_an_input_error(self):
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "missing", "claims.md")
            with self.assertRaises(script_io.InputError) as refused:
                script_io.write_text(path, "x")
            self.assertTrue(
                str(refused.exception).startswith(f"{path}: cannot write it ("), refused.exception
            )


class Failing(unittest.TestCase):
    def test_one_line_on_stderr_and_exit_2(self):
        code = "import script_io; script_io.failing('plot')('results: no such folder')"
        done = subprocess.run(
            [sys.executable, "-c", code],
            capture_output=True,
            text=True,
            cwd=os.path.join(REPOSITORY, "scripts"),
        )
        self.assertEqual(done.returncode, 2)
        self.assertEqual(done.stderr, "plot: results: no such folder\n")
        self.assertEqual(done.stdout, "")


if __name__ == "__main__":
    unittest.main()
