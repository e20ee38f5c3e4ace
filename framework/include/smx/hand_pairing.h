// The pairing properties of a component that pairs a stream with the hand poses of its stamps (the
// collision detector's images, the grasp executor's collisions and motion ends): declared once here,
// with the Pairing options they give.
#pragma once

#include <smx/params.h>

#include <cstdint>
#include <string>

namespace smx {

struct HandPairingSettings
{
    double handToleranceMs = 5.0; // a message takes the hand pose nearest its stamp within ± this
    double pairingWaitS = 3.0;    // a message waits this long for the hand pose of its stamp

    // A Pairing's options for the hand poses: the nearest within the tolerance, waiting pairingWaitS.
    template <class Options>
    Options nearest() const
    {
        Options o;
        o.tolerance = int64_t(handToleranceMs * 1e6);
        o.timeout_s = pairingWaitS;
        return o;
    }
    // For a state that holds until the next (an object pose, a hand pose as where a motion ended): the
    // newest at or before the stamp, after pairingWaitS the best there is.
    template <class Options>
    Options atOrBefore() const
    {
        Options o;
        o.match = decltype(o.match)::AtOrBefore;
        o.timeout_s = pairingWaitS;
        o.best_on_timeout = true;
        return o;
    }
};

// `what` takes the hand pose of its stamp ("an image", "a collision"); `waits` is what the wait
// property's description says of the wait.
inline ParamBindings<HandPairingSettings> handPairingBindings(const std::string& what, const std::string& waits)
{
    ParamBindings<HandPairingSettings> b;
    b.bind("hand_tolerance_ms", &HandPairingSettings::handToleranceMs)
        .unit("ms")
        .range(0, 10000)
        .description(what + " takes the hand pose nearest its stamp within ± this");
    b.bind("pairing_wait_s", &HandPairingSettings::pairingWaitS).unit("s").range(0.01, 600).description(waits);
    return b;
}

} // namespace smx
