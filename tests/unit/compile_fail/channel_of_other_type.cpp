// Must not compile: an int32 channel taken as a real one.
#include <usph/sdk.hpp>
constexpr usph_channel_desc channels[] = {
    usph::sdk::channel("toy_counts", "counts", "1", USPH_CHANNEL_INT32, 1, 0)};
constexpr auto counts = usph::sdk::channel_handle<usph_real>(channels, "toy_counts");
int main() { return int(counts.index); }
