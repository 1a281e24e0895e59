#pragma once
// One monotonic host clock for every device, so fault times and host-side
// timestamps from different threads can be compared.
namespace sma::dev {
double hostTime_s(); // seconds since the first call in this process
}
