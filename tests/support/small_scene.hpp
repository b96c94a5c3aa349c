#pragma once
// A short straight channel with a terminus line and ~70 icebergs frozen into
// 1 m of sea ice, shared by the DEM facade and time-scale tests (tests/melange).
#include <cmath>

#include "melange/dem.hpp"
#include "melange/scene/channel.hpp"
#include "melange/scene/scene.hpp"

namespace fjord::testing {

// A short straight channel with walls, a terminus line pushing at 10 m/h and
// a block of touching icebergs of three sizes, frozen into 1 m of sea ice.
inline melange::MelangeState small_scene() {
    melange::ChannelParams c;
    c.shape = melange::ChannelShape::straight;
    c.width_m = 1200.0;
    c.length_m = 2400.0;
    melange::MelangeState s;
    melange::add_channel_walls(s.elements, c, 917.0);
    melange::add_terminus_line(s.elements, c, 917.0);
    const double radii[3] = {40.0, 55.0, 70.0};
    int k = 0;
    for (double x = 150.0; x < 1500.0; x += 142.0)
        for (double y = -480.0; y <= 480.0; y += 142.0, ++k) {
            const std::size_t i = s.elements.add(x, y, radii[k % 3], 2.0 * radii[k % 3], 917.0, melange::Kind::iceberg);
            s.elements.vx_m_s[i] = 0.01 * std::sin(0.7 * k);
            s.elements.vy_m_s[i] = 0.01 * std::cos(1.3 * k);
        }
    for (std::size_t i = 0; i < s.elements.size(); ++i)
        if (s.elements.kind[i] == melange::Kind::terminus) s.elements.vx_m_s[i] = 10.0 / 3600.0;
    s.elements.update_derived();
    s.channel = c;
    s.terminus_width_m = c.width_m;
    s.sea_ice_thickness_m = 1.0;
    s.next_refreeze_s = 0.0;
    return s;
}

inline melange::DemParams params(melange::laws::BondDamping damping = melange::laws::BondDamping::maxwell) {
    melange::DemParams p;
    p.bond.damping_model = damping;
    p.sea_ice.max_gap_m = 80.0;
    p.sea_ice.refreeze_interval_s = 40.0;
    return p;
}

}  // namespace fjord::testing
