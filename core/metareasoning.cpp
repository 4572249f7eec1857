#include "core/metareasoning.hpp"
