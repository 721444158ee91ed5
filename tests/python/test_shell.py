"""The shell functions (under dash) and the bash completion."""

import os
import shutil
import subprocess
import sys
import unittest

import gpfixture

FUNCTIONS = os.path.join(gpfixture.TOP, "share", "sh", "gp-functions.sh")
BASH_COMPLETION = os.path.join(gpfixture.TOP, "share", "sh", "gp-completion.bash")
ZSH_COMPLETION = os.path.join(gpfixture.TOP, "share", "sh", "_gp-completion.zsh")
SHELL = shutil.which("dash") or "sh"


class ShellTests(gpfixture.RootCase):
    def setUp(self):
        super().setUp()
        self.env["PATH"] = gpfixture.BIN + os.pathsep + os.environ.get("PATH", "")
        self.make("ms:dev:evolution:biped.batch-001:data:config:text", {"run.cfg": "x\n"})
        self.make("ms:dev:evolution:biped.batch-001:run-001:syntax:text")
        self.make("ms:dev:evolution:bipedbalance.batch-002:data:config:text")
        self.make("ms:dev:visualisation:biped.batch-001:run-001:geometry:obj", {"a.obj": "v"})
        self.make("ms:dev:visualisation:biped.batch-001:run-002:geometry:obj")
        self.make("ms:dev:visualisation:creature.batch-001:run-001:frames:mp4")

    def sh(self, script, shell=SHELL):
        result = subprocess.run([shell, "-c", script], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, env=self.env, cwd=self.tmp,
                                universal_newlines=True, timeout=30)
        return result.returncode, result.stdout, result.stderr

    def functions(self, script):
        return self.sh(". %s; %s" % (FUNCTIONS, script))

    def test_scripts_parse(self):
        for shell in ("sh", SHELL):
            self.assertEqual(self.sh("%s -n %s" % (shell, FUNCTIONS))[0], 0)
        self.assertEqual(self.sh("bash -n " + BASH_COMPLETION)[0], 0)
        if shutil.which("zsh"):
            self.assertEqual(self.sh("zsh -n " + ZSH_COMPLETION)[0], 0)

    def test_pcd_changes_directory(self):
        status, out, err = self.functions(
            "pcd ms:dev:evolution:biped.batch-001:data && pwd")
        self.assertEqual((status, err), (0, ""))
        self.assertEqual(os.path.realpath(out.strip()),
                         os.path.realpath(self.path("ms:dev:evolution:biped.batch-001:data")))

    def test_pcd_refuses_ambiguous_and_missing(self):
        status, out, err = self.functions("pcd 'ms:dev:+'; echo $?; pwd")
        self.assertIn("matches more than one directory", err)
        self.assertEqual(out.splitlines()[0], "1")
        self.assertEqual(os.path.realpath(out.splitlines()[1]), os.path.realpath(self.tmp))
        status, out, err = self.functions("pcd ms:nothing; echo $?")
        self.assertEqual(out, "1\n")
        status, out, err = self.functions("pcd; echo $?")
        self.assertEqual(out, "2\n")
        self.assertIn("usage: pcd ADDRESS", err)

    def test_plsbatch_pads_the_batch_number(self):
        status, out, _ = self.functions("plsbatch bip 1")
        self.assertEqual(status, 0)
        self.assertEqual(out.splitlines(), [
            "ms:dev:evolution:biped.batch-001:data:config:text",
            "ms:dev:evolution:biped.batch-001:run-001:syntax:text",
            "ms:dev:visualisation:biped.batch-001:run-001:geometry:obj",
            "ms:dev:visualisation:biped.batch-001:run-002:geometry:obj"])
        _, out, _ = self.functions("plsbatch biped 2")
        self.assertEqual(out, "ms:dev:evolution:bipedbalance.batch-002:data:config:text\n")

    def test_visualisation_listings(self):
        _, out, _ = self.functions("plsobj biped")
        self.assertEqual(out.splitlines(), [
            "ms:dev:visualisation:biped.batch-001:run-001:geometry:obj",
            "ms:dev:visualisation:biped.batch-001:run-002:geometry:obj\tempty"])
        _, out, _ = self.functions("plsmpeg")
        self.assertEqual(out, "ms:dev:visualisation:creature.batch-001:run-001:frames:mp4\tempty\n")
        _, out, _ = self.functions("plsvis cre")
        self.assertEqual(out, "ms:dev:visualisation:creature.batch-001:run-001:frames\n")
        status, out, err = self.functions("plstiff")
        self.assertEqual((status, out), (1, ""))
        _, out, _ = self.functions("plsconfig")
        self.assertEqual(out.splitlines(), [
            "ms:dev:evolution:biped.batch-001:data:config:text",
            "ms:dev:evolution:bipedbalance.batch-002:data:config:text"])

    @unittest.skipUnless(shutil.which("bash"), "bash missing")
    def test_bash_completion_level_by_level(self):
        script = ('. %s; complete -p pls pcp prm pcd | wc -l; '
                  'for line in "pls ms:dev:evolution:bi" "prm ms:dev:visualisation:creature.batch-001:run-001:frames:" '
                  '"pcd ms:d" "pcp -"; do COMP_LINE=$line; COMP_POINT=${#line}; '
                  '_gp_complete ${line%%%% *}; printf "[%%s]" "${COMPREPLY[@]}"; echo; done'
                  % BASH_COMPLETION)
        status, out, err = self.sh(script, shell="bash")
        self.assertEqual(status, 0, err)
        lines = out.splitlines()
        self.assertEqual(lines[0].strip(), "4")
        # bash splits words at ":", so only the part after the last ":" is offered.
        self.assertEqual(lines[1], "[biped.][bipedbalance.]")
        self.assertEqual(lines[2], "[mp4 ]")
        self.assertEqual(lines[3], "[dev:]")
        self.assertIn("[-n]", lines[4])
        self.assertIn("[-f]", lines[4])

    @unittest.skipUnless(shutil.which("bash"), "bash missing")
    def test_bash_completion_of_the_genetic_tools(self):
        script = ('. %s; '
                  'for line in "gp-evolve -c qua" "gp-batch --popu" "gp-evolve --stopF" "ghost-render --gener" '
                  '"gp-evolve ms:dev:evolution:bi" "ghost-render ms:dev:evolution:biped.batch-001:r" '
                  '"gp-plot ms:dev:evolution:biped.batch-001:" "gp-tui ms:d" "gp-sim --tr"; do COMP_LINE=$line; '
                  'COMP_POINT=${#line}; _gp_complete ${line%%%% *}; printf "[%%s]" "${COMPREPLY[@]}"; echo; done; '
                  'complete -p gp-evolve gp-batch ghost-render gp-plot gp-tui gp-init | wc -l'
                  % BASH_COMPLETION)
        status, out, err = self.sh(script, shell="bash")
        self.assertEqual(status, 0, err)
        lines = out.splitlines()
        self.assertEqual(lines[0], "[quartic-cube][quartic]")   # shipped configs by name
        self.assertEqual(lines[1], "[--population=]")      # config keys
        self.assertEqual(lines[2], "[--stopFitness=]")
        self.assertIn("[--generation]", lines[3])
        self.assertEqual(lines[4], "[biped.][bipedbalance.]")   # addresses
        self.assertEqual(lines[5], "[run-001:]")
        self.assertIn("[data:]", lines[6])
        self.assertEqual(lines[7], "[dev:]")
        self.assertEqual(lines[8], "[--trace]")
        self.assertEqual(lines[9].strip(), "6")

    @unittest.skipUnless(shutil.which("zsh"), "zsh missing")
    def test_zsh_completion_helpers(self):
        # The helpers, with compadd and _files standing in for the completion
        # system: the candidates they offer.
        script = ('compadd() { while [[ $1 == -* ]]; do [[ $1 == -- ]] && { shift; break }; '
                  '[[ $1 == -S ]] && shift; shift; done; print -l -- "$@" }; _files() { }; '
                  'compdef() { }; source %s; '
                  'print -- "-- config"; _gp_config; print -- "-- keys"; _gp_key; '
                  'print -- "-- address"; PREFIX=ms:dev:evolution:bi SUFFIX= _gp_address'
                  % ZSH_COMPLETION)
        status, out, err = self.sh(script, shell="zsh")
        self.assertEqual(status, 0, err)
        config = out.split("-- keys")[0]
        keys = out.split("-- keys")[1].split("-- address")[0].split()
        address = out.split("-- address")[1].split()
        self.assertIn("quartic", config.split())
        self.assertIn("creature", config.split())
        self.assertIn("--population=", keys)
        self.assertIn("--elitism=", keys)
        self.assertIn("--stopFitness=", keys)
        self.assertEqual(address, ["ms:dev:evolution:biped.", "ms:dev:evolution:bipedbalance."])

    def test_default_root_without_home(self):
        # Under cron or a bare runner HOME may be unset: the shell scripts and
        # the Python tools both fall back to the account's home directory.
        import pwd
        for name in ("HOME", "GP_DATA_ROOT"):
            self.env.pop(name, None)
        code, out, err = self.sh("bindir=%s/bin; . %s/share/sh/gp-common.sh; data_root"
                                 % (gpfixture.TOP, gpfixture.TOP))
        expected = os.path.join(pwd.getpwuid(os.getuid()).pw_dir, "gp-data")
        self.assertEqual((code, out, err), (0, expected + "\n", ""))
        sys_path = os.path.join(gpfixture.TOP, "pipeline")
        code, out, err = self.sh(
            "python3 -c 'import sys; sys.path.insert(0, \"%s\"); import gppipe; print(gppipe.data_root())'"
            % sys_path)
        self.assertEqual((code, out), (0, expected + "\n"), err)


class InstalledLayoutTests(gpfixture.RootCase):
    def test_tools_find_their_library_when_installed(self):
        # make install puts the tools in PREFIX/bin, the library in PREFIX/share/gp/pipeline.
        prefix = os.path.join(self.tmp, "prefix")
        os.makedirs(os.path.join(prefix, "bin"))
        shutil.copytree(os.path.join(gpfixture.TOP, "pipeline"),
                        os.path.join(prefix, "share", "gp", "pipeline"))
        shutil.copy(os.path.join(gpfixture.TOP, "VERSION"), os.path.join(prefix, "share", "gp"))
        for tool in ("pls", "pcp", "prm", "gp-tui", "gp-view"):
            shutil.copy(os.path.join(gpfixture.BIN, tool), os.path.join(prefix, "bin"))
            result = subprocess.run([os.path.join(prefix, "bin", tool), "--version"],
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                    env=self.env, universal_newlines=True, timeout=30)
            self.assertEqual((result.returncode, result.stdout, result.stderr),
                             (0, "%s (gp toolkit) %s\n" % (tool, gpfixture.VERSION), ""))
        # A link to an installed tool works too.
        os.symlink(os.path.join(prefix, "bin", "pls"), os.path.join(self.tmp, "pls"))
        self.make("job")
        result = subprocess.run([os.path.join(self.tmp, "pls")], stdout=subprocess.PIPE,
                                env=self.env, universal_newlines=True, timeout=30)
        self.assertEqual(result.stdout, "job\n")


class CommonOptionsTests(gpfixture.RootCase):
    def test_help_version_and_bad_options(self):
        # Every data-root tool: -h/--help and --version on stdout with
        # status 0, an unknown option as "TOOL: ..." on stderr with status 2.
        for tool in ("pls", "pcp", "prm", "gp-tui", "gp-view"):
            run = lambda *args: subprocess.run(
                [sys.executable, os.path.join(gpfixture.BIN, tool)] + list(args),
                stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=self.env,
                universal_newlines=True, timeout=30, stdin=subprocess.DEVNULL)
            for flag in ("-h", "--help"):
                result = run(flag)
                self.assertEqual(result.returncode, 0, tool)
                self.assertTrue(result.stdout.startswith("usage: " + tool), result.stdout)
            result = run("--version")
            self.assertEqual((result.returncode, result.stdout), (0, "%s (gp toolkit) %s\n" % (tool, gpfixture.VERSION)))
            result = run("--no-such-option")
            self.assertEqual(result.returncode, 2, tool)
            self.assertEqual(result.stdout, "")
            self.assertTrue(result.stderr.startswith(tool + ": "), result.stderr)
