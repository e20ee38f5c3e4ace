#include <smx/component.h>
namespace smx::foo {}
