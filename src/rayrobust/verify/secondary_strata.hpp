// Moved to secondary/strata.hpp with the secondary-ray driver; this forwarding header
// stays only until campaign.cpp (edited in parallel elsewhere) includes the new path.
#pragma once

#include "rayrobust/verify/secondary/strata.hpp"
