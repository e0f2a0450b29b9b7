# Foot contacts (ground truth of the simulator), per foot in leg order LF, RF, LH, RH.
#
# header.frame_id: the frame of the forces ("world").
# foot:       foot names ("LF_FOOT", ...), 4 entries.
# in_contact: the summed normal force of the foot exceeds the contact threshold.
# force:      force of the ground ON the foot (N), world frame.
Header header
string[] foot
bool[] in_contact
geometry_msgs/Vector3[] force
