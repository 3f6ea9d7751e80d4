// Being written (config work): ParamSpec builders, validateParameters, formatParameters.
#include "vilog/parameters.h"
