"""File conversions pcp makes when the Format level changes.

Images go through OpenImageIO's oiiotool, image sequences become a movie
through ffmpeg (mp4, webm, gif, mpeg), OBJ geometry is written as PLY or
OFF here, and an OBJ sequence becomes one animated glTF .glb (gpgltf).  Each
converter writes to a temporary name beside the target and renames it, so
a failed conversion never leaves a half-written file.
"""

import os
import shutil
import subprocess
import tempfile

import gpfile
import gpgltf

# Format level -> file extension written there.
IMAGE_FORMATS = {"png": "png", "tiff": "tif", "tif": "tif", "jpg": "jpg",
                 "jpeg": "jpg", "exr": "exr", "ppm": "ppm", "bmp": "bmp",
                 "tga": "tga", "hdr": "hdr", "dpx": "dpx"}
IMAGE_EXTENSIONS = {"png", "tif", "tiff", "jpg", "jpeg", "exr", "ppm", "pgm",
                    "pnm", "bmp", "tga", "hdr", "dpx"}
GEOMETRY_FORMATS = {"ply": "ply", "off": "off"}
# The same codecs as ghost-render --movie (lib/render/movie.cc); video
# sides are padded to even numbers for 4:2:0.
_EVEN = ["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"]
MOVIE_FORMATS = {"mp4": ("mp4", _EVEN + ["-c:v", "libx264", "-preset", "veryfast", "-crf", "20",
                                         "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4"]),
                 "webm": ("webm", _EVEN + ["-c:v", "libvpx-vp9", "-deadline", "realtime", "-cpu-used", "8",
                                           "-b:v", "0", "-crf", "36", "-pix_fmt", "yuv420p", "-f", "webm"]),
                 "gif": ("gif", ["-vf", "split[a][b];[a]palettegen=max_colors=128[p];[b][p]paletteuse=dither=bayer",
                                 "-f", "gif"]),
                 "mpeg": ("mpg", _EVEN + ["-c:v", "mpeg1video", "-q:v", "2", "-pix_fmt", "yuv420p", "-f", "mpeg"]),
                 "mpg": ("mpg", _EVEN + ["-c:v", "mpeg1video", "-q:v", "2", "-pix_fmt", "yuv420p", "-f", "mpeg"])}
GLTF_FORMATS = {"glb": "glb", "gltf": "glb"}
FRAME_RATE = 25


class ConversionError(Exception):
    pass


def extension(name):
    return os.path.splitext(name)[1][1:].lower()


def stem(name):
    return os.path.splitext(name)[0]


def need_program(name, package):
    if shutil.which(name) is None:
        raise ConversionError("%s is needed for this conversion but is not installed "
                              "(Debian package %s)" % (name, package))


def _run(command):
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            stdin=subprocess.DEVNULL, universal_newlines=True)
    if result.returncode != 0:
        message = (result.stderr or result.stdout).strip().splitlines()
        raise ConversionError("%s failed: %s" % (command[0], message[-1] if message
                                                 else "exit status %d" % result.returncode))


def convert_image(source, target):
    need_program("oiiotool", "openimageio-tools")
    gpfile.replace(target, lambda tmp: _run(["oiiotool", source, "-o", tmp]))


def make_movie(frames, target, movie_format):
    """Join image files (in the given order) into one movie."""
    need_program("ffmpeg", "ffmpeg")
    args = MOVIE_FORMATS[movie_format][1]
    ext = extension(frames[0])
    if any(extension(f) != ext for f in frames):
        raise ConversionError("frames for %s are not all .%s files" % (target, ext))
    with tempfile.TemporaryDirectory(prefix="pcp-frames-") as folder:
        # ffmpeg wants numbered names; links give it them without copying.
        for number, frame in enumerate(frames, 1):
            os.symlink(os.path.abspath(frame),
                       os.path.join(folder, "frame-%06d.%s" % (number, ext)))
        pattern = os.path.join(folder, "frame-%06d." + ext)
        gpfile.replace(target, lambda tmp: _run(
            ["ffmpeg", "-nostdin", "-loglevel", "error", "-y", "-framerate",
             str(FRAME_RATE), "-i", pattern] + args + ["-threads", "1", tmp]))


def make_gltf(frames, target, name):
    """Join an OBJ sequence (in the given order) into one animated .glb."""
    def write(tmp):
        try:
            data = gpgltf.obj_sequence_to_glb(frames, name)
        except (gpgltf.GltfError, ValueError) as e:
            raise ConversionError(str(e))
        with open(tmp, "wb") as out:
            out.write(data)
    gpfile.replace(target, write)


def _obj_index(token, count, source, line_number):
    """A 0-based vertex index from an OBJ face token (v, v/t, v/t/n, v//n)."""
    text = token.split("/")[0]
    try:
        index = int(text)
    except ValueError:
        raise ConversionError("%s:%d: bad face vertex %r" % (source, line_number, token))
    index = index - 1 if index > 0 else count + index
    if not 0 <= index < count:
        raise ConversionError("%s:%d: face vertex %s does not exist" %
                              (source, line_number, text))
    return index


def read_obj(source):
    """Vertices (as the number strings written) and faces (index lists) of an OBJ."""
    vertices, faces = [], []
    with open(source, encoding="utf-8", errors="replace") as f:
        pending = ""
        for line_number, line in enumerate(f, 1):
            line = pending + line.split("#", 1)[0].rstrip()
            if line.endswith("\\"):
                pending = line[:-1] + " "
                continue
            pending = ""
            words = line.split()
            if not words:
                continue
            if words[0] == "v":
                xyz = words[1:4]
                try:
                    [float(w) for w in xyz]
                except ValueError:
                    xyz = []
                if len(xyz) != 3:
                    raise ConversionError("%s:%d: a vertex needs three numbers" %
                                          (source, line_number))
                vertices.append(xyz)
            elif words[0] == "f":
                face = [_obj_index(w, len(vertices), source, line_number) for w in words[1:]]
                if len(face) < 3:
                    raise ConversionError("%s:%d: a face needs three vertices" %
                                          (source, line_number))
                faces.append(face)
            # Normals, texture coordinates, groups and materials are dropped:
            # PLY and OFF here carry positions and faces only.
    return vertices, faces


def _write_ply(vertices, faces, out, source_name):
    out.write("ply\nformat ascii 1.0\ncomment converted from %s\n" % source_name)
    out.write("element vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
              % len(vertices))
    out.write("element face %d\nproperty list uchar int vertex_indices\nend_header\n"
              % len(faces))
    for v in vertices:
        out.write(" ".join(v) + "\n")
    for face in faces:
        out.write("%d %s\n" % (len(face), " ".join(map(str, face))))


def _write_off(vertices, faces, out, source_name):
    out.write("OFF\n# converted from %s\n%d %d 0\n" % (source_name, len(vertices), len(faces)))
    for v in vertices:
        out.write(" ".join(v) + "\n")
    for face in faces:
        out.write("%d %s\n" % (len(face), " ".join(map(str, face))))


def convert_geometry(source, target, geometry_format):
    vertices, faces = read_obj(source)
    writer = _write_ply if geometry_format == "ply" else _write_off

    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as out:
            writer(vertices, faces, out, os.path.basename(source))
    gpfile.replace(target, write)


def plan(names, from_format, to_format, movie_name):
    """How to turn the files of one Format directory into another Format.

    Returns a list of (kind, source names, target name); kind is "image",
    "geometry" or "movie".  Raises ConversionError for a file that cannot
    be converted, or a converter that is not installed, before anything is
    done.  A movie is named MOVIE_NAME.EXT.
    """
    steps = []
    if to_format in MOVIE_FORMATS:
        frames = [n for n in names if extension(n) in IMAGE_EXTENSIONS]
        others = [n for n in names if n not in frames]
        if others:
            raise ConversionError("cannot make a %s movie from %s" % (to_format, others[0]))
        if frames:
            need_program("ffmpeg", "ffmpeg")
            steps.append(("movie", frames, "%s.%s" % (movie_name, MOVIE_FORMATS[to_format][0])))
        return steps
    if to_format in GLTF_FORMATS:
        objs = [n for n in names if extension(n) == "obj"]
        others = [n for n in names if n not in objs]
        if others:
            raise ConversionError("cannot make a glTF motion from %s" % others[0])
        if objs:
            steps.append(("gltf", objs, "%s.%s" % (movie_name, GLTF_FORMATS[to_format])))
        return steps
    for name in names:
        ext = extension(name)
        if to_format in IMAGE_FORMATS and ext in IMAGE_EXTENSIONS:
            need_program("oiiotool", "openimageio-tools")
            steps.append(("image", [name], stem(name) + "." + IMAGE_FORMATS[to_format]))
        elif to_format in GEOMETRY_FORMATS and ext == "obj":
            steps.append(("geometry", [name], stem(name) + "." + to_format))
        else:
            raise ConversionError("no conversion of %s from %s to %s" %
                                  (name, from_format, to_format))
    return steps


def perform(kind, sources, target, to_format):
    if kind == "image":
        convert_image(sources[0], target)
    elif kind == "geometry":
        convert_geometry(sources[0], target, to_format)
    elif kind == "movie":
        make_movie(sources, target, to_format)
    elif kind == "gltf":
        make_gltf(sources, target, os.path.splitext(os.path.basename(target))[0])
