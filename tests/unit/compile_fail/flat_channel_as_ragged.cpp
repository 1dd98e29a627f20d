// Must not compile: a flat channel taken as ragged.
#include <usph/sdk.hpp>
constexpr usph_channel_desc channels[] = {
    usph::sdk::channel("toy_volume", "volume", "m^3", USPH_CHANNEL_REAL, 1, 0)};
constexpr auto v = usph::sdk::ragged_handle<usph_real>(channels, "toy_volume");
int main() { return int(v.index); }
