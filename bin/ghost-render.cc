// ghost-render: draws the motion of an evolved individual as ghosted stills,
// frame sequences, movies, OBJ sequences and glTF.  Replaying is lib/render/replay.cc,
// drawing lib/render/renderer.cc.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "gp/address.hpp"
#include "gp/cli.hpp"
#include "gp/rundir.hpp"
#include "render/gltf.hpp"
#include "render/movie.hpp"
#include "render/image.hpp"
#include "render/obj_export.hpp"
#include "render/renderer.hpp"
#include "render/replay.hpp"
#include "sim/trace.hpp"

using namespace render;
namespace fs = std::filesystem;

namespace {

const char usage[] =
    "usage: ghost-render [-c CFG] [-s SEED] [-g GEN] [-v] [-o OUT] [--trace FILE] [--ghosts N]\n"
    "                    [--every STEPS | --spacing DIST] [--size WxH] [--no-ground] [--no-shadows]\n"
    "                    [--camera X,Y,Z] [--look X,Y,Z] [--fov DEG] [--test K] [--obj DIR]\n"
    "                    [--frames DIR] [--movie FILE] [--gltf FILE] [--grid CxR] [--generation N]\n"
    "                    [--no-labels] [--force] [INPUT]\n"
    "Re-simulates one individual (a record file, '-', a run directory or a run address)\n"
    "and draws its motion as ghosted stills; --trace draws a recorded trace instead.\n"
    "A run gives its best individual (syntax/text/best.sx), --generation N that\n"
    "generation's best.  OUT and DIR may be paths or data-root addresses.\n"
    "  -o OUT          the image written (a path or an address; default the run's ghost:png)\n"
    "  --trace FILE    draw a trace gp-sim --trace wrote instead of replaying\n"
    "  --generation N  from a run: generation N's best (gen-NNN.sx); -g N does the same\n"
    "  --force         draw a replay whose fitness differs from the record's (else exit 1)\n"
    "  --ghosts N      how many stills of the motion\n"
    "  --every STEPS   a still every STEPS steps\n"
    "  --spacing DIST  a still every DIST travelled\n"
    "  --size WxH      the image's size in pixels (default 1280x720)\n"
    "  --no-ground     no ground plane\n"
    "  --no-shadows    no shadows\n"
    "  --no-labels     no label (id, fitness, generation, direction of travel) over the image or cells\n"
    "  --camera X,Y,Z  the camera's position\n"
    "  --look X,Y,Z    the point the camera looks at (with --camera)\n"
    "  --fov DEG       the vertical field of view\n"
    "  --test K        the character's test K (from 0)\n"
    "  --obj DIR       write an OBJ file a frame into DIR\n"
    "  --frames DIR    write an image a frame into DIR\n"
    "  --movie FILE    write a movie (.mp4, .webm or .gif, through ffmpeg), frames labelled\n"
    "  --gltf FILE     write the motion as animated glTF 2.0 (FILE.glb), one node per body\n"
    "  --grid CxR      the best C*R of the generation side by side, best.sx's generation by default\n";

const std::vector<gp::ToolOption> options = {
    {"-o", true},         {"--trace", true},  {"--ghosts", true},  {"--every", true},  {"--spacing", true},
    {"--size", true},     {"--no-ground", false}, {"--no-shadows", false}, {"--camera", true}, {"--look", true},
    {"--fov", true},      {"--test", true},   {"--obj", true},     {"--frames", true}, {"--grid", true},
    {"--generation", true}, {"--force", false}, {"--movie", true},    {"--gltf", true}, {"--no-labels", false},
};

// "1280x720" -> {1280, 720}.
std::pair<int, int> parse_pair(const std::string& opt, const std::string& text, int max) {
	int a = 0, b = 0;
	char x = 0, rest = 0;
	if (std::sscanf(text.c_str(), "%d%c%d%c", &a, &x, &b, &rest) != 3 || (x != 'x' && x != 'X') || a < 1 || b < 1 ||
	    a > max || b > max)
		throw gp::UsageError("option " + opt + " needs WxH with sides from 1 to " + std::to_string(max) + ", not '" +
		                     text + "'");
	return {a, b};
}

double parse_double(const std::string& opt, const std::string& text) {
	char* end = nullptr;
	double v = std::strtod(text.c_str(), &end);
	if (text.empty() || *end || !std::isfinite(v)) throw gp::UsageError("option " + opt + " needs a number, not '" + text + "'");
	return v;
}

Vec3 parse_point(const std::string& opt, const std::string& text) {
	double v[3];
	size_t start = 0;
	for (int i = 0; i < 3; i++) {
		size_t comma = text.find(',', start);
		if ((i < 2) != (comma != std::string::npos)) throw gp::UsageError("option " + opt + " needs X,Y,Z, not '" + text + "'");
		v[i] = parse_double(opt, text.substr(start, comma - start));
		start = comma + 1;
	}
	return {v[0], v[1], v[2]};
}

struct Request {
	ViewOptions view;
	int width = 1280, height = 720;
	int grid_cols = 0, grid_rows = 0;  // 0: no grid
};

Request read_request(const gp::Cli& cli) {
	Request r;
	if (cli.has("--every") && cli.has("--spacing")) throw gp::UsageError("give --every or --spacing, not both");
	if (cli.has("--ghosts")) {
		r.view.ghosts.count = int(cli.get_int("--ghosts"));
		if (r.view.ghosts.count < 1) throw gp::UsageError("--ghosts needs at least 1");
	}
	if (cli.has("--every")) {
		r.view.ghosts.every = cli.get_int("--every");
		if (r.view.ghosts.every < 1) throw gp::UsageError("--every needs at least 1 step");
	}
	if (cli.has("--spacing")) {
		r.view.ghosts.spacing = parse_double("--spacing", cli.get("--spacing"));
		if (r.view.ghosts.spacing <= 0) throw gp::UsageError("--spacing needs a positive distance");
	}
	if (cli.has("--size")) std::tie(r.width, r.height) = parse_pair("--size", cli.get("--size"), 16384);
	if (cli.has("--grid")) std::tie(r.grid_cols, r.grid_rows) = parse_pair("--grid", cli.get("--grid"), 8);
	r.view.scene.ground = !cli.has("--no-ground");
	r.view.scene.shadows = !cli.has("--no-shadows");
	r.view.labels = !cli.has("--no-labels");
	if (cli.has("--camera")) r.view.eye = parse_point("--camera", cli.get("--camera"));
	if (cli.has("--look")) r.view.look = parse_point("--look", cli.get("--look"));
	if (cli.has("--look") && !cli.has("--camera")) throw gp::UsageError("--look needs --camera");
	if (cli.has("--fov")) {
		r.view.fov = parse_double("--fov", cli.get("--fov"));
		if (r.view.fov <= 1 || r.view.fov >= 170) throw gp::UsageError("--fov needs degrees between 1 and 170");
	}
	if (cli.has("--test")) {
		r.view.test = int(cli.get_int("--test"));
		if (r.view.test < 0) throw gp::UsageError("--test needs a test number from 0");
	}
	return r;
}

// An output given as a path or as an 8-level address (whose format level
// names the extension); `name` is the file name used inside an address.
struct Output {
	std::string path;  // a file for images, a directory for sequences
	std::string format;
};

Output resolve_output(const std::string& text, const std::string& name, bool directory) {
	if (!gp::looks_like_address(text)) {
		gp::confine_path(text);  // refused when a link leads it out of the data root
		std::string ext = fs::path(text).extension().string();
		return {text, ext.empty() ? "png" : ext.substr(1)};
	}
	std::vector<std::string> levels = gp::parse_address(text);
	if (levels.size() != gp::level_count)
		throw std::runtime_error("address \"" + text + "\" must name all 8 levels, down to Section:Format");
	std::string dir = gp::confine(gp::data_root(), gp::address_path(levels));
	make_directories(dir);
	return {directory ? dir : dir + "/" + name + "." + levels[gp::Format], levels[gp::Format]};
}

std::string address_output(const std::vector<std::string>& run, const std::string& section, const std::string& format) {
	return gp::format_address(gp::visualisation_address(run, section, format));
}

ImageMetadata metadata(const std::vector<const sim::Trace*>& traces, const std::string& character,
                       std::optional<uint64_t> seed) {
	std::string ids, fitnesses;
	for (const sim::Trace* t : traces) {
		if (!ids.empty()) ids += ' ', fitnesses += ' ';
		ids += t->id.empty() ? "-" : t->id;
		fitnesses += gp::format_number(t->fitness);
	}
	std::string what = traces.size() > 1 ? "best " + std::to_string(traces.size()) + " individuals: " : "";
	std::string desc = "ghosted motion of " + what + ids + " (fitness " + fitnesses + ")";
	if (!character.empty()) desc += ", character " + character;
	if (seed) desc += ", seed " + std::to_string(*seed);
	ImageMetadata meta = {{"ImageDescription", desc},
	                      {"Software", std::string("ghost-render (gp toolkit) ") + GP_VERSION},
	                      {"gp:id", ids},
	                      {"gp:fitness", fitnesses}};
	if (seed) meta.push_back({"gp:seed", std::to_string(*seed)});
	if (!character.empty()) meta.push_back({"gp:character", character});
	return meta;
}

int run(gp::Cli& cli) {
	Request req = read_request(cli);
	if (cli.args.size() > 1) throw gp::UsageError("one input at most");
	if (cli.has("--trace") && !cli.args.empty()) throw gp::UsageError("give an INPUT or --trace, not both");
	if (cli.has("--trace") && req.grid_cols) throw gp::UsageError("--grid draws individuals, not a trace");
	// Output names checked before the simulation runs.
	if (cli.has("--movie") && !gp::looks_like_address(cli.get("--movie"))) movie_format(cli.get("--movie"));
	if (cli.has("--gltf") && !gp::looks_like_address(cli.get("--gltf")) && fs::path(cli.get("--gltf")).extension() != ".glb")
		throw gp::UsageError("--gltf writes a binary glTF file: name it FILE.glb");

	std::vector<sim::Trace> traces;
	std::string character;
	std::optional<uint64_t> seed;
	std::optional<std::vector<std::string>> run_address;
	int generation = 0;
	if (cli.has("--trace")) {
		const std::string& file = cli.get("--trace");
		traces.push_back(sim::read_trace(gp::read_file(file), file == "-" ? "standard input" : file));
		character = traces[0].character;
	} else {
		int gen = 0;
		if (cli.has("--generation")) {
			gen = int(cli.get_int("--generation"));
			if (gen < 1) throw gp::UsageError("--generation needs a generation from 1");
		}
		std::string input = cli.args.empty() ? "-" : cli.args[0];
		Source src = find_source(input, gen, req.grid_cols > 0);
		if (gen && !src.run_dir)
			throw gp::UsageError("--generation picks a generation of a run; for a file of records give -g");
		// On a run, -g N picks generation N's file as --generation does.
		if (src.run_dir && !gen && cli.generation > 0) src = find_source(input, cli.generation, req.grid_cols > 0);
		size_t count = req.grid_cols ? size_t(req.grid_cols * req.grid_rows) : 1;
		Replay r = replay(cli, src, count, cli.has("--force"));
		traces = std::move(r.traces);
		if (req.grid_cols && traces.size() < count)
			std::fprintf(stderr,
			             "ghost-render: warning: %s has %zu individual%s for the %dx%d grid's %zu cells; %zu left empty\n",
			             src.records.c_str(), traces.size(), traces.size() == 1 ? "" : "s", req.grid_cols, req.grid_rows,
			             count, count - traces.size());
		character = r.character;
		seed = r.seed;
		run_address = src.run_address;
		generation = src.generation;
	}
	const sim::Trace& first = traces[0];
	std::string name = first.id.empty() ? "ghost" : first.id;
	if (req.grid_cols) {
		char buf[32];
		std::snprintf(buf, sizeof buf, "grid-gen-%03d", generation > 0 ? generation : cli.generation);
		name = buf;
	}

	bool sequences = cli.has("--obj") || cli.has("--frames") || cli.has("--movie") || cli.has("--gltf");
	std::string image_out = cli.has("-o") ? cli.get("-o") : "";
	if (image_out.empty() && !sequences) {
		if (!run_address) throw gp::UsageError("no output: give -o FILE or -o ADDRESS (or a run address as INPUT)");
		image_out = address_output(*run_address, "ghost", "png");
	}

	std::vector<const sim::Trace*> drawn;
	for (const sim::Trace& t : traces) drawn.push_back(&t);
	ImageMetadata meta = metadata(drawn, character, seed);
	Renderer renderer(req.width, req.height);
	auto report = [&](const std::string& what) {
		if (cli.show_progress()) std::fprintf(stderr, "ghost-render: wrote %s\n", what.c_str());
	};

	if (!image_out.empty()) {
		Output out = resolve_output(image_out, name, false);
		Image img;
		if (req.grid_cols) {
			std::vector<GridCell> cells;
			for (size_t i = 0; i < traces.size(); i++) cells.push_back({&traces[i], int(i) + 1});
			img = renderer.grid_image(cells, req.grid_cols, req.grid_rows, req.view);
		} else {
			img = renderer.ghost_image(first, req.view);
		}
		write_image(out.path, img, meta);
		report(out.path);
	}
	long stride = req.view.ghosts.every > 0 ? req.view.ghosts.every : 1;
	if (cli.has("--obj")) {
		Output out = resolve_output(cli.get("--obj"), name, true);
		int n = write_obj_sequence(first, req.view.test, stride, out.path);
		report(std::to_string(n) + " OBJ files to " + out.path);
	}
	if (cli.has("--frames")) {
		Output out = resolve_output(cli.get("--frames"), name, true);
		std::string format = gp::looks_like_address(cli.get("--frames")) ? out.format : "png";
		int n = write_frame_images(renderer, first, req.view, stride, out.path, format, meta);
		report(std::to_string(n) + " frames to " + out.path);
	}
	if (cli.has("--movie")) {
		Output out = resolve_output(cli.get("--movie"), name, false);
		long s = req.view.ghosts.every > 0 ? stride : movie_stride(first.dt);
		int n = write_movie(renderer, first, req.view, s, 1.0 / (first.dt * double(s)), out.path);
		report(out.path + " (" + std::to_string(n) + " frames)");
	}
	if (cli.has("--gltf")) {
		Output out = resolve_output(cli.get("--gltf"), name, false);
		if (out.format != "glb") throw gp::UsageError("--gltf writes a binary glTF file: name it FILE.glb");
		int n = write_gltf(first, req.view.test, stride, out.path);
		report(out.path + " (" + std::to_string(n) + " frames of " + std::to_string(first.shapes.size()) + " bodies)");
	}
	return 0;
}

}  // namespace

int main(int argc, char** argv) { return gp::run_tool("ghost-render", usage, options, argc, argv, run); }
