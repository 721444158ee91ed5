"""pcp: copy the contents of data-root directories, converting formats."""

import os
import shutil

import gpcli
import gpconvert
import gpfile
import gppipe

DESCRIPTION = """\
Copy the contents of the directories that SRC matches to DST, creating
directories as needed.  When SRC and DST are full addresses with different
Format levels, convert: images through oiiotool, OBJ geometry to PLY or
OFF, image sequences to an mp4, webm, gif or mpeg movie through ffmpeg,
OBJ sequences to one animated glTF (glb).  A lone "+"
in a level of DST means "the same as in the source".  Existing files are
never overwritten without -f.  See pcp(1) and gp-address(7)."""


def target_of(source, dst):
    """The target directory of one matched source: DST with "+" filled in."""
    return tuple(s if d == "+" else d for s, d in zip(source, dst))


def check_target_dir(root, levels):
    """Refuse a target whose existing part is not a directory inside the root."""
    real_root = os.path.realpath(root)
    path = root
    for name in levels:
        path = os.path.join(path, name)
        if not os.path.lexists(path):
            return
        if not os.path.isdir(path):
            raise gpcli.Failure("%s exists and is not a directory" % path)
        if not gppipe.inside(real_root, os.path.realpath(path)):
            raise gpcli.Failure("%s leads outside the data root" % path)


def plan(root, sources, dst):
    """The operations that copy every source: (verb, sources, target, format)."""
    ops, made = [], set()
    for source in sources:
        target = target_of(source, dst)
        if target == source:
            raise gpcli.Failure("source and destination are the same directory %s"
                                % gppipe.format_address(source))
        convert = len(source) == gppipe.DEPTH and source[-1] != target[-1]
        below = [()] + [d[len(source):] for d in gppipe.descendants(root, source)]
        for rel in below:
            from_dir, to_dir = source + rel, target + rel
            check_target_dir(root, to_dir)
            to_path = os.path.join(root, *to_dir)
            if to_dir not in made and not os.path.isdir(to_path):
                ops.append(("mkdir", [], to_path, None))
            made.add(to_dir)
            names = gppipe.files(root, from_dir)
            if convert:
                try:
                    steps = gpconvert.plan(names, source[-1], target[-1],
                                           "%s-%s" % (source[5], source[6]))
                except gpconvert.ConversionError as e:
                    raise gpcli.Failure(str(e))
            else:
                steps = [("copy", [name], name) for name in names]
            from_path = os.path.join(root, *from_dir)
            for verb, names_in, name_out in steps:
                ops.append((verb, [os.path.join(from_path, n) for n in names_in],
                            os.path.join(to_path, name_out), target[-1]))
    return ops


def describe(op):
    verb, sources, target, _ = op
    if verb == "mkdir":
        return "mkdir %s" % target
    if verb in ("movie", "gltf"):
        return verb + " %s (%d frames) %s" % (os.path.dirname(sources[0]), len(sources), target)
    return "%s %s %s" % ("copy" if verb == "copy" else "convert", sources[0], target)


def check_collisions(ops, force, interactive):
    """Refuse two sources for one target, and existing targets without -f/-i."""
    seen, problems = {}, []
    for verb, sources, target, _ in ops:
        if verb == "mkdir":
            continue
        if target in seen:
            problems.append("%s and %s would both be copied to %s"
                            % (seen[target], sources[0], target))
        seen[target] = sources[0]
        if os.path.isdir(target):
            problems.append("%s exists and is a directory" % target)
        elif os.path.lexists(target) and not (force or interactive):
            problems.append("%s exists (use -f to overwrite)" % target)
    for problem in problems[:-1]:
        gpcli.warn(problem)
    if problems:
        raise gpcli.Failure(problems[-1])


def copy_file(source, target):
    gpfile.replace(target, lambda tmp: shutil.copy2(source, tmp))


def main(argv):
    p = gpcli.parser("pcp", DESCRIPTION)
    p.add_argument("-n", dest="dry_run", action="store_true",
                   help="show what would be done, do nothing")
    p.add_argument("-v", dest="verbose", action="store_true",
                   help="list each directory made and file copied")
    p.add_argument("-i", dest="interactive", action="store_true",
                   help="ask before overwriting a file")
    p.add_argument("-f", dest="force", action="store_true",
                   help="overwrite existing files")
    p.add_argument("source", metavar="SRC")
    p.add_argument("destination", metavar="DST")
    args = p.parse_args(argv)

    src = gpcli.parse_address(args.source)
    dst = gpcli.parse_address(args.destination)
    for index, name in enumerate(dst):
        if "+" in name and name != "+":
            raise gpcli.Failure('address "%s": %s of DST must be a name or a lone "+" '
                                '(same as the source)' % (args.destination,
                                                          gppipe.level_label(index)),
                                gpcli.USAGE)
    if len(src) != len(dst):
        raise gpcli.Failure("SRC has %d levels but DST has %d; both must name the same level"
                            % (len(src), len(dst)), gpcli.USAGE)
    root = gppipe.data_root()
    gppipe.check_root(root)
    sources = gppipe.match(root, src)
    if not sources:
        raise gpcli.Failure("no directory matches %s" % args.source)

    ops = plan(root, sources, dst)
    check_collisions(ops, args.force, args.interactive)
    if args.dry_run:
        for op in ops:
            print(gpcli.escaped(describe(op)))
        return gpcli.OK

    status = gpcli.OK
    for op in ops:
        verb, sources_in, target, to_format = op
        if verb == "mkdir":
            os.makedirs(target, exist_ok=True)
        else:
            if os.path.lexists(target) and args.interactive and not gpcli.ask(
                    "overwrite %s" % target):
                continue
            try:
                if verb == "copy":
                    copy_file(sources_in[0], target)
                else:
                    gpconvert.perform(verb, sources_in, target, to_format)
            except (OSError, gpconvert.ConversionError) as e:
                gpcli.warn(str(e))
                status = gpcli.FAILURE
                continue
        if args.verbose:
            print(gpcli.escaped(describe(op)), flush=True)
    return status
