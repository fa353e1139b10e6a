/* a lower layer reaching up: layers.sh must name this line */
#include "sim/sim.h"
