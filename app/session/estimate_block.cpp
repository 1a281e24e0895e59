#include "app/session/estimate_block.h"

#include "devices/common/device_fault.h"

namespace sma::app {

void registerSessionMetaTypes() {
    dev::registerDeviceMetaTypes();
    qRegisterMetaType<EstimateBlockPtr>();
    qRegisterMetaType<dev::DeviceFault>();
}

} // namespace sma::app
