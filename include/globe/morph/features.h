// Feature points and feature-constrained parametrization for the morph stage: they live in the
// sphere stage (sphere/constrain.h) so that `globe param` / `globe remesh --pin` reach them too.
#pragma once

#include "globe/sphere/constrain.h"
