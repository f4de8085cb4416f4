// The image files of a geometry image moved to the gim stage, which owns that data; this header
// keeps the old include path working.
#pragma once

#include "globe/gim/image_io.h"
