#include "server/report/scene_svg.h"

#include "server/report/scene_json.h"

namespace conav::report {

// The one set of drawing rules is scene_drawing's (the operator page renders it too).
std::string scene_svg(const Scene& s) { return render_svg(scene_drawing(s)); }

}  // namespace conav::report
