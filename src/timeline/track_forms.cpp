// Track values for every form: keys, formulas (expr), audio envelopes, and added formulas.

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "core/error.h"
#include "timeline/timeline.h"

namespace j4d {

namespace {

double evalChecked(const Expr& e, const ExprVars& v, const SourceLoc& loc, const std::string& key, double frame) {
    double r = e.eval(v);
    if (!std::isfinite(r))
        throw InputError(loc, key,
                         fmt::format("\"{}\" is {} at frame {:g} (t = {:.4g} s){}", e.text(),
                                     std::isnan(r) ? "not a number" : "infinite", frame, v.t,
                                     std::isnan(r) ? "" : " (a division by zero?)"));
    return r;
}

}  // namespace

std::vector<double> Track::valueAt(double frame, const ExprVars& vars) const {
    const std::string key = "tracks." + target.path;
    std::vector<double> v;
    if (!expr.empty()) {
        for (size_t i = 0; i < expr.size(); ++i)
            v.push_back(evalChecked(*expr[i], vars, exprLocs[i], key + ".expr", frame));
    } else if (isAudio) {
        // Per frame; linear between frames (a whole frame reads its own value exactly).
        auto at = [&](double f) { return f >= 0 && f < double(envelope.size()) ? envelope[size_t(f)] : 0.0; };
        const double f0 = std::floor(frame), u = frame - f0;
        const double last = std::max(0.0, double(envelope.size()) - 1);
        double e = u == 0 ? at(f0) : (1 - u) * at(std::clamp(f0, 0.0, last)) + u * at(std::clamp(f0 + 1, 0.0, last));
        for (size_t i = 0; i < audioLo.size(); ++i) v.push_back(audioLo[i] + (audioHi[i] - audioLo[i]) * e);
    } else {
        v = interpolate(keys, frame);
    }
    for (size_t i = 0; i < add.size() && i < v.size(); ++i)
        v[i] += evalChecked(*add[i], vars, addLocs[i], key + ".add", frame);
    return v;
}

}  // namespace j4d
