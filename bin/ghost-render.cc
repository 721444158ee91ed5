// ghost-render: draws the motion of an evolved individual as ghosted stills.
// The work is in lib/render (ghost_cli.cc).
#include "render/ghost_cli.hpp"

int main(int argc, char** argv) { return render::ghost_render_main(argc, argv); }
