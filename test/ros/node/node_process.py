"""The process of a ROS node, for the rostests that measure it: its pid (asked over the node's
XML-RPC API) and its resident memory (from /proc/<pid>/status)."""
import xmlrpc.client

import rosgraph
import rospy


def node_pid(node_name):
    api = rosgraph.Master(rospy.get_name()).lookupNode(node_name)
    code, _, pid = xmlrpc.client.ServerProxy(api).getPid(rospy.get_name())
    if code != 1:
        raise RuntimeError('getPid of %s failed' % node_name)
    return pid


def memory_kb(pid, key='VmRSS'):
    """VmRSS (resident now) or VmHWM (peak resident) in kB."""
    with open('/proc/%d/status' % pid) as status:
        for line in status:
            if line.startswith(key + ':'):
                return int(line.split()[1])
    raise RuntimeError('no %s in /proc/%d/status' % (key, pid))


def alive(pid):
    try:
        with open('/proc/%d/status' % pid) as status:
            return 'State:\tZ' not in status.read()
    except IOError:
        return False
