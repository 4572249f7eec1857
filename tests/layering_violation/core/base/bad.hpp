// A deliberate break of the floors: the layering check must refuse it.
#include "core/search/belief.hpp"
