// The ghost-render tool: choose what to draw (a record, a run, a trace),
// replay it, and write images, frames and OBJ sequences.
#pragma once

namespace render {

int ghost_render_main(int argc, char** argv);

}  // namespace render
