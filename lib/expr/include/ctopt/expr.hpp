/// \file
/// ctopt/expr.hpp — umbrella header of the expression module (ctopt::expr).
///
/// Expressions with compile-time dimensions whose Jacobians are computed by reverse chaining; see
/// ctopt/expr/node.hpp for the design, the tangent conventions and the node interface.
#pragma once

#include "ctopt/expr/arithmetic.hpp"
#include "ctopt/expr/constant.hpp"
#include "ctopt/expr/group_ops.hpp"
#include "ctopt/expr/linearize.hpp"
#include "ctopt/expr/node.hpp"
#include "ctopt/expr/print.hpp"
#include "ctopt/expr/segment.hpp"
#include "ctopt/expr/shared.hpp"
#include "ctopt/expr/variable.hpp"
#include "ctopt/expr/vector_functions.hpp"
