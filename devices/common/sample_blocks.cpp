#include "devices/common/sample_blocks.h"

#include "devices/common/device_fault.h"
#include "devices/common/host_clock.h"

namespace sma::dev {

void registerDeviceMetaTypes() {
    static const bool done = [] {
        hostTime_s(); // starts the shared host clock
        qRegisterMetaType<RawBlockPtr>();
        qRegisterMetaType<RigBlockPtr>();
        qRegisterMetaType<proto::LinkStats>();
        qRegisterMetaType<DeviceFault>();
        return true;
    }();
    (void)done;
}

} // namespace sma::dev
