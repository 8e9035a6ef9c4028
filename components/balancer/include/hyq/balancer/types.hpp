#pragma once
// The balancer speaks the support line's vocabulary (hyq/support_line/types.hpp:
// stance pairs, virtual coordinates, their indices and signs).
#include "hyq/support_line/types.hpp"

namespace hyq::balancer {

namespace model = hyq::model;

using support_line::kMaxPreviewSamples;
using support_line::kMl;
using support_line::kMpitch;
using support_line::kMs;
using support_line::kMswing;
using support_line::kMyaw;
using support_line::kNumMotion;
using support_line::kNumVirtual;
using support_line::kY0;
using support_line::kYh;
using support_line::kYm;
using support_line::kYp;
using support_line::MappingMatrix;
using support_line::MotionVector;
using support_line::PreviewWindow;
using support_line::stance_legs;
using support_line::stance_set;
using support_line::StanceLegs;
using support_line::StancePair;
using support_line::to_string;
using support_line::VirtualMatrix;
using support_line::VirtualRow;
using support_line::VirtualVector;

}  // namespace hyq::balancer
