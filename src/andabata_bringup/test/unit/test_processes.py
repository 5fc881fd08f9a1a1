import signal
import socket
import subprocess
import sys

from andabata_bringup.processes import alive, free_port, stop_pid


def test_a_free_port_can_be_bound():
    port = free_port()
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(('localhost', port))


def test_stop_pid_escalates_to_a_process_that_ignores_sigint():
    code = 'import signal, time; signal.signal(signal.SIGINT, signal.SIG_IGN); print(1, flush=True); time.sleep(60)'
    proc = subprocess.Popen([sys.executable, '-c', code], stdout=subprocess.PIPE)
    proc.stdout.readline()  # its handler is set
    assert alive(proc.pid)
    stop_pid(proc.pid, signal.SIGINT, timeout=0.5)
    assert not alive(proc.pid)
    assert proc.poll() is not None
