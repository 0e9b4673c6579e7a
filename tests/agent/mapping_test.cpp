// Known answers for the mapping rules, the layout equation and the context templates.
#include "agent/mapping.h"

#include <gtest/gtest.h>

#include <cmath>

#include "agent/context.h"
#include "scene/world.h"

namespace sa::agent {
namespace {

constexpr double kDeg = M_PI / 180;

TEST(Mapping, ClockToAngle) {
  EXPECT_NEAR(clock_to_radians({12, 0}), 0, 1e-12);
  EXPECT_NEAR(clock_to_radians({3, 0}), -M_PI / 2, 1e-12);  // right
  EXPECT_NEAR(clock_to_radians({9, 0}), M_PI / 2, 1e-12);   // left
  EXPECT_NEAR(clock_to_radians({6, 0}), M_PI, 1e-12);
  EXPECT_NEAR(clock_to_radians({11, 50}), 5 * kDeg, 1e-12);  // 10 minutes = 5 degrees
  EXPECT_NEAR(clock_to_radians({10, 5}), 57.5 * kDeg, 1e-12);
  EXPECT_NEAR(clock_to_radians({1, 30}), -45 * kDeg, 1e-12);
  for (Clock c : {Clock{12, 0}, Clock{3, 0}, Clock{10, 5}, Clock{6, 59}, Clock{11, 50}}) {
    Clock back = radians_to_clock(clock_to_radians(c));
    EXPECT_EQ(back.hour, c.hour);
    EXPECT_EQ(back.minute, c.minute);
  }
  EXPECT_EQ(clock_text({10, 5}), "10:05");
}

TEST(Mapping, DirectionSpansFollowTheTable) {
  EXPECT_EQ(direction_of({11, 15}), Direction::kFront);
  EXPECT_EQ(direction_of({12, 44}), Direction::kFront);
  EXPECT_EQ(direction_of({12, 45}), Direction::kFrontRight);
  EXPECT_EQ(direction_of({2, 14}), Direction::kFrontRight);
  EXPECT_EQ(direction_of({3, 0}), Direction::kRight);
  EXPECT_EQ(direction_of({4, 0}), Direction::kBackRight);
  EXPECT_EQ(direction_of({6, 0}), Direction::kBack);
  EXPECT_EQ(direction_of({7, 0}), Direction::kBackLeft);
  EXPECT_EQ(direction_of({9, 0}), Direction::kLeft);
  EXPECT_EQ(direction_of({10, 5}), Direction::kFrontLeft);
  EXPECT_EQ(direction_of({11, 14}), Direction::kFrontLeft);
  auto [from, to] = clock_span(Direction::kFront);
  EXPECT_DOUBLE_EQ(from, 11.25);
  EXPECT_DOUBLE_EQ(to, 0.75);  // 12:45
  auto [bf, bt] = clock_span(Direction::kBackLeft);
  EXPECT_DOUBLE_EQ(bf, 6.75);
  EXPECT_DOUBLE_EQ(bt, 8.25);
  EXPECT_EQ(clock_text(clock_centre(Direction::kFrontLeft)), "10:30");
  EXPECT_EQ(parse_direction("front-left"), Direction::kFrontLeft);
  EXPECT_EQ(parse_formation("Vis-a-vis"), Formation::kVisAVis);
  EXPECT_FALSE(parse_formation("circle").has_value());
}

TEST(Mapping, HallDistanceClasses) {
  EXPECT_EQ(distance_range(DistanceClass::kInterpersonal), std::make_pair(0.5, 0.7));
  EXPECT_EQ(distance_range(DistanceClass::kSocial), std::make_pair(0.7, 1.2));
  EXPECT_EQ(distance_range(DistanceClass::kPublic), std::make_pair(1.2, 2.0));
  EXPECT_DOUBLE_EQ(distance_for(DistanceClass::kSocial, 0), 0.95);
  EXPECT_DOUBLE_EQ(distance_for(DistanceClass::kSocial, 1.5), 1.2);
  EXPECT_DOUBLE_EQ(distance_for(DistanceClass::kInterpersonal, 0.55), 0.55);
  EXPECT_DOUBLE_EQ(distance_for(DistanceClass::kPublic, 0.3), 1.2);
}

TEST(Mapping, MovementAngleIsClockwiseFromAhead) {
  auto [f0, l0] = movement_to_metres(0, 20);
  EXPECT_NEAR(f0, 0.2, 1e-12);
  EXPECT_NEAR(l0, 0, 1e-12);
  auto [f1, l1] = movement_to_metres(90, 30);  // right
  EXPECT_NEAR(f1, 0, 1e-12);
  EXPECT_NEAR(l1, -0.3, 1e-12);
  auto [f2, l2] = movement_to_metres(315, 10);  // front-left
  EXPECT_NEAR(f2, 0.1 * std::cos(45 * kDeg), 1e-12);
  EXPECT_NEAR(l2, 0.1 * std::sin(45 * kDeg), 1e-12);
  auto [f3, l3] = movement_to_metres(180, 40);
  EXPECT_NEAR(f3, -0.4, 1e-12);
  EXPECT_NEAR(l3, 0, 1e-12);
}

// p_II = p_I + d [cos(a_I + theta), sin(a_I + theta)], a_II = a_I + theta + pi - phi.
TEST(Mapping, FormationsGiveTheAppendixPlacement) {
  auto place = [](Formation f, double d) {
    auto [b, a] = formation_clocks(f, true);
    Layout l = layout_from_clocks(b, a, d);
    return place_partner({0, 0, 0}, l.theta_deg * kDeg, l.phi_deg * kDeg, l.distance_m);
  };
  TopView v = place(Formation::kVisAVis, 1.0);  // straight ahead, facing back
  EXPECT_NEAR(v.u, 1.0, 1e-12);
  EXPECT_NEAR(v.v, 0.0, 1e-12);
  EXPECT_NEAR(std::cos(v.alpha), -1.0, 1e-12);
  TopView s = place(Formation::kSideBySide, 0.6);  // on A's left, same facing
  EXPECT_NEAR(s.u, 0.0, 1e-12);
  EXPECT_NEAR(s.v, 0.6, 1e-12);
  EXPECT_NEAR(std::cos(s.alpha), 1.0, 1e-12);
  TopView l = place(Formation::kLShaped, 1.0);  // front-left at 45 deg, facing -90 deg
  EXPECT_NEAR(l.u, std::cos(45 * kDeg), 1e-12);
  EXPECT_NEAR(l.v, std::sin(45 * kDeg), 1e-12);
  EXPECT_NEAR(std::sin(l.alpha), -1.0, 1e-12);
  // A general case against the equation written out: a_I = 30 deg, theta 20, phi -10, d 1.5.
  TopView g = place_partner({1.0, 2.0, 30 * kDeg}, 20 * kDeg, -10 * kDeg, 1.5);
  EXPECT_NEAR(g.u, 1.0 + 1.5 * std::cos(50 * kDeg), 1e-12);
  EXPECT_NEAR(g.v, 2.0 + 1.5 * std::sin(50 * kDeg), 1e-12);
  EXPECT_NEAR(g.alpha, (30 + 20 + 180 + 10) * kDeg, 1e-12);
}

TEST(Mapping, ALayoutReadsAsItsNearestFormationAndDistanceClass) {
  // Each formation's own layout, on either side, reads back as that formation.
  for (Formation f : {Formation::kVisAVis, Formation::kLShaped, Formation::kSideBySide})
    for (bool left : {true, false}) {
      auto [b, a] = formation_clocks(f, left);
      EXPECT_EQ(formation_of(layout_from_clocks(b, a, 1.0)), f) << formation_name(f) << left;
    }
  // Captured placements: 20 degrees off ahead is still face to face, 30 is L-shaped, 70 side
  // by side; theta wraps (340 = -20).
  EXPECT_EQ(formation_of(Layout{20, 0, 1}), Formation::kVisAVis);
  EXPECT_EQ(formation_of(Layout{340, 0, 1}), Formation::kVisAVis);
  EXPECT_EQ(formation_of(Layout{-30, 30, 1}), Formation::kLShaped);
  EXPECT_EQ(formation_of(Layout{70, -70, 1}), Formation::kSideBySide);
  EXPECT_EQ(distance_class_of(0.6), DistanceClass::kInterpersonal);
  EXPECT_EQ(distance_class_of(0.7), DistanceClass::kSocial);
  EXPECT_EQ(distance_class_of(1.2), DistanceClass::kSocial);
  EXPECT_EQ(distance_class_of(1.5), DistanceClass::kPublic);
}

TEST(Context, DescribesClockDirectionsDistanceAndHeads) {
  RoundView view;
  view.start_s = 5.0;
  view.last_frame = 149;
  view.person[0].body = {0, 0, 0};
  view.person[1].body = {1.0, 0, M_PI};
  view.person[0].head_alpha = 0;                // toward B
  view.person[1].head_alpha = M_PI - M_PI / 2;  // B looks to its right (3:00)
  EXPECT_NEAR(partner_angle(view.person[0], view.person[1]), 0, 1e-12);
  EXPECT_NEAR(partner_angle(view.person[1], view.person[0]), 0, 1e-12);
  EXPECT_EQ(describe_view(view),
            "At 5.0 s, B is at A's 12:00 direction (front), 1.00 m away; A is at B's 12:00 "
            "direction (front). A's head points to A's 12:00 (toward B). B's head points to B's "
            "3:00 (away from A). A can see B by turning the head. B can see A by turning the "
            "head.");
}

}  // namespace
}  // namespace sa::agent
