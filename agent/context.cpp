#include "agent/context.h"

#include <fmt/format.h>

#include <cmath>

namespace sa::agent {
namespace {

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

std::string clock_phrase(double angle) {
  Clock c = radians_to_clock(angle);
  std::string dir = direction_name(direction_of(c));
  for (char& ch : dir) ch = ch == '_' ? '-' : ch;
  return fmt::format("{} direction ({})", clock_text(c), dir);
}

}  // namespace

double partner_angle(const PersonView& p, const PersonView& q) {
  return wrap(std::atan2(q.body.v - p.body.v, q.body.u - p.body.u) - p.body.alpha);
}

double distance_between(const PersonView& p, const PersonView& q) {
  return std::hypot(q.body.u - p.body.u, q.body.v - p.body.v);
}

double head_angle(const PersonView& p) { return wrap(p.head_alpha - p.body.alpha); }

std::string describe_view(const RoundView& view) {
  const PersonView& a = view.person[0];
  const PersonView& b = view.person[1];
  std::string out = fmt::format(
      "{} B is at A's {}, {:.2f} m away; A is at B's {}.",
      view.last_frame < 0 ? "At the start," : fmt::format("At {:.1f} s,", view.start_s),
      clock_phrase(partner_angle(a, b)), distance_between(a, b), clock_phrase(partner_angle(b, a)));
  for (int p = 0; p < 2; ++p) {
    const PersonView& me = view.person[p];
    const PersonView& other = view.person[1 - p];
    double off = std::abs(wrap(head_angle(me) - partner_angle(me, other)));
    const char* toward = off < 20 * M_PI / 180 ? "toward" : "away from";
    out += fmt::format(" {}'s head points to {}'s {} ({} {}).", p ? 'B' : 'A', p ? 'B' : 'A',
                       clock_text(radians_to_clock(head_angle(me))), toward, p ? 'A' : 'B');
  }
  // A head turn reaches about 100 degrees to either side (gaze predictor's "positional
  // influence": a partner further round needs a body turn).
  for (int p = 0; p < 2; ++p) {
    bool sees = std::abs(partner_angle(view.person[p], view.person[1 - p])) <= 100 * M_PI / 180;
    out += fmt::format(" {} {} {} by turning the head.", p ? 'B' : 'A',
                       sees ? "can see" : "cannot see", p ? 'A' : 'B');
  }
  return out;
}

}  // namespace sa::agent
