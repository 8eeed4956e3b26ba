// The assembled force of one contact (kernel/contact_law.hpp): the signs of docs/model.md §2.
#include "kernel/contact_law.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace mcdem;

namespace {
using Elastic =
    EffectSet<effects::NoDamping, effects::NoFriction, effects::NoRolling, effects::NoMultiContact>;
using Damped = EffectSet<effects::ViscousDamping, effects::NoFriction, effects::NoRolling,
                         effects::NoMultiContact>;
using Frictional = EffectSet<effects::ViscousDamping, effects::MindlinFriction, effects::NoRolling,
                             effects::NoMultiContact>;

const double radius = 5e-3, overlap = 1e-5, r_star = 0.5 * radius, m_star = 6.5e-4, dt = 1e-6;
const ContactGeometry geometry{{1, 0, 0}, overlap, radius - 0.5 * overlap, radius - 0.5 * overlap};

PairConstants constants(double restitution, double friction) {
  PairConstants c;
  c.effective_modulus = 5.5e6;
  c.effective_shear_modulus = 2.2e6;
  c.damping_factor = damping_factor(restitution);
  c.friction = friction;
  return c;
}
} // namespace

TEST(ContactLaw, ElasticForcePushesThePairApart) {
  Vec3 spring;
  const auto f =
      contact_force<Elastic>(geometry, {}, {}, r_star, m_star, constants(1.0, 0.0), spring, dt);
  const double hertz = 4.0 / 3.0 * 5.5e6 * std::sqrt(r_star) * std::pow(overlap, 1.5);
  EXPECT_NEAR(f.force_on_a.x, -hertz, 1e-14 * hertz); // a is pushed along −n, away from b
  EXPECT_EQ(f.force_on_a.y, 0.0);
  EXPECT_NEAR(f.elastic_normal_force, hertz, 1e-14 * hertz);
}

TEST(ContactLaw, DampingResistsApproachAndSeparation) {
  Vec3 spring;
  const PairConstants c = constants(0.5, 0.0);
  const BodyMotion closing{{0.1, 0, 0}, {}}, opening{{-0.1, 0, 0}, {}};
  const double elastic =
      contact_force<Damped>(geometry, {}, {}, r_star, m_star, c, spring, dt).force_on_a.x;
  const double approaching =
      contact_force<Damped>(geometry, closing, {}, r_star, m_star, c, spring, dt).force_on_a.x;
  const double separating =
      contact_force<Damped>(geometry, opening, {}, r_star, m_star, c, spring, dt).force_on_a.x;
  // γ_n v_n by hand: γ_n = factor √(S_n m*), S_n = 2 E* √(R* δ).
  const double gamma =
      damping_factor(0.5) * std::sqrt(2.0 * 5.5e6 * std::sqrt(r_star * overlap) * m_star);
  EXPECT_NEAR(approaching - elastic, -gamma * 0.1, 1e-12 * gamma);
  EXPECT_NEAR(separating - elastic, gamma * 0.1, 1e-12 * gamma);
}

TEST(ContactLaw, FrictionOpposesSlipAtTheContactPoint) {
  const PairConstants c = constants(0.5, 0.5);
  // a slides along +y over b: the force on a has a −y part.
  Vec3 spring;
  const BodyMotion sliding{{0, 0.01, 0}, {}};
  const auto f = contact_force<Frictional>(geometry, sliding, {}, r_star, m_star, c, spring, dt);
  EXPECT_LT(f.tangential_on_a.y, 0.0);
  EXPECT_NEAR(f.tangential_on_a.x, 0.0, 1e-18);
  EXPECT_GT(spring.y, 0.0);
  // The same slip made by spin alone: a spinning about +z at ω moves its contact point
  // (at +lever n = +x) with ω × lever x̂ = +y ω lever.
  Vec3 spun_spring;
  const BodyMotion spinning{{}, {0, 0, 0.01 / geometry.lever_a}};
  const auto g =
      contact_force<Frictional>(geometry, spinning, {}, r_star, m_star, c, spun_spring, dt);
  EXPECT_NEAR(g.tangential_on_a.y, f.tangential_on_a.y, 1e-12 * std::abs(f.tangential_on_a.y));
}

TEST(ContactLaw, SwappingThePartnersNegatesEverything) {
  // The contact seen from b: normal reversed, motions swapped. The engine always evaluates a pair
  // in canonical order (so its two sides agree bit for bit, tested in tests/kernel); here the
  // law itself must give the negatives, to rounding: the relative velocity is summed in another
  // order, a few ulps of each term.
  const PairConstants c = constants(0.7, 0.4);
  const BodyMotion a{{0.02, -0.01, 0.005}, {1.0, 2.0, -3.0}}, b{{-0.01, 0.03, 0.0}, {0.5, 0, 1}};
  ContactGeometry reversed = geometry;
  reversed.normal = -geometry.normal;
  Vec3 spring_ab{1e-7, 2e-7, 0}, spring_ba = -spring_ab;
  const auto ab = contact_force<Frictional>(geometry, a, b, r_star, m_star, c, spring_ab, dt);
  const auto ba = contact_force<Frictional>(reversed, b, a, r_star, m_star, c, spring_ba, dt);
  const double scale = norm(ab.force_on_a);
  EXPECT_LT(norm(ab.force_on_a + ba.force_on_a), 1e-13 * scale);
  EXPECT_LT(norm(ab.tangential_on_a + ba.tangential_on_a), 1e-13 * scale);
  EXPECT_LT(norm(spring_ab + spring_ba), 1e-13 * norm(spring_ab));
}
