# The paper's bridge world (Fig. 1): a start platform, a bridge over a pit and
# a far platform, along +x and centred on y = 0. The platform tops and the
# bridge's top are at `height`; the pit's floor at z = 0. Metres.
kind: bridge
height: 0.6
bridge_length: 1.5
bridge_width: 0.06
bridge_start_x: 0.0          # x of the bridge's start edge
platform_length: 2.0
platform_width: 2.0
