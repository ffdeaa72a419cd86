# One WiFi scan: the access points (BSSIDs) a robot's WiFi interface heard and how strongly.
# ROS has no standard message for it; wivi defines this one (docs/ros2.md).
#
# header.stamp: the time the scan's results were read (wivi's simulated data: the scenario's
# clock, seconds since day 0, 00:00). header.frame_id: the frame of the WiFi antenna
# (wivi writes base_link).
#
# Not heard: an AP the scan did not hear is simply absent from bssids. A node that reports a
# fixed list of APs may list one it did not hear with rssi_dbm = NOT_HEARD instead; readers
# treat both alike. NOT_HEARD is never a reading (readings are in [-150, 0] dBm).

int16 NOT_HEARD=127

std_msgs/Header header

# BSSIDs heard, lowercase "aa:bb:cc:dd:ee:ff", each at most once, one per entry of rssi_dbm.
string[] bssids

# Received signal strength of each BSSID, in dBm, as the driver reports it (an integer), or
# NOT_HEARD.
int16[] rssi_dbm
