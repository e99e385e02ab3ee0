//! One HTTP/1.1 GET on a connection of its own, the way a phone's small
//! server wants it: phyphox's server takes one connection at a time and
//! breaks a kept-alive one, so every request says `Connection: close` and
//! reads to the end. Bounded: a connect and every read time out, and a
//! reply larger than `MAX_REPLY_BYTES` is refused. A client crate would
//! keep a pool and follow redirects, neither of which this wants.

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream, ToSocketAddrs};
use std::time::Duration;

/// The largest reply read (bytes): minutes of three axes at a phone's
/// rate are a few MB of JSON.
const MAX_REPLY_BYTES: u64 = 64 << 20;

/// Why a request failed, in words, and whether the host answered at all.
#[derive(Debug, Clone, PartialEq)]
pub struct HttpError {
    /// In words.
    pub said: String,
    /// No connection could be made (nothing listens, or nothing answers).
    pub unreachable: bool,
}

/// The address `host_port` names ("192.168.0.42:8080", "phone.local").
pub fn resolve(host_port: &str, default_port: u16) -> Result<SocketAddr, String> {
    let with_port = if host_port
        .rsplit_once(':')
        .is_some_and(|(_, p)| p.parse::<u16>().is_ok())
    {
        host_port.to_string()
    } else {
        format!("{host_port}:{default_port}")
    };
    with_port
        .to_socket_addrs()
        .map_err(|e| format!("{host_port}: not an address this computer can resolve ({e})"))?
        .next()
        .ok_or_else(|| format!("{host_port}: the name resolves to no address"))
}

/// GETs `path` from `addr`; the body of a 200 reply.
pub fn get(addr: SocketAddr, path: &str, timeout: Duration) -> Result<Vec<u8>, HttpError> {
    let fail = |said: String, unreachable: bool| HttpError { said, unreachable };
    let mut s = TcpStream::connect_timeout(&addr, timeout).map_err(|e| {
        fail(
            format!(
                "no connection to {addr} within {:.0} s ({e})",
                timeout.as_secs_f64()
            ),
            true,
        )
    })?;
    let io = |e: std::io::Error| {
        let slow = matches!(
            e.kind(),
            std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
        );
        fail(
            if slow {
                format!(
                    "{addr} did not answer within {:.1} s",
                    timeout.as_secs_f64()
                )
            } else {
                format!("the connection to {addr} broke ({e})")
            },
            false,
        )
    };
    s.set_read_timeout(Some(timeout)).map_err(io)?;
    s.set_write_timeout(Some(timeout)).map_err(io)?;
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: {addr}\r\nAccept: application/json\r\nConnection: close\r\n\r\n"
    )
    .map_err(io)?;
    let mut reply = Vec::new();
    s.take(MAX_REPLY_BYTES)
        .read_to_end(&mut reply)
        .map_err(io)?;
    let head_end = reply
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .ok_or_else(|| {
            fail(
                format!(
                    "{addr} closed the connection before a whole reply ({} bytes)",
                    reply.len()
                ),
                false,
            )
        })?;
    let head = String::from_utf8_lossy(&reply[..head_end]).to_string();
    let body = &reply[head_end + 4..];
    let status = head.lines().next().unwrap_or("");
    let code = status.split_whitespace().nth(1).unwrap_or("");
    if code != "200" {
        return Err(fail(
            format!("{addr} answered {path} with \"{status}\""),
            false,
        ));
    }
    let header = |name: &str| {
        head.lines().skip(1).find_map(|l| {
            let (k, v) = l.split_once(':')?;
            k.trim()
                .eq_ignore_ascii_case(name)
                .then(|| v.trim().to_string())
        })
    };
    if header("transfer-encoding").is_some_and(|v| v.eq_ignore_ascii_case("chunked")) {
        return dechunk(body)
            .ok_or_else(|| fail(format!("{addr}: a chunked reply broke off"), false));
    }
    match header("content-length").and_then(|v| v.parse::<usize>().ok()) {
        Some(n) if body.len() < n => Err(fail(
            format!(
                "{addr} closed the connection {} bytes into a reply of {n}",
                body.len()
            ),
            false,
        )),
        Some(n) => Ok(body[..n].to_vec()),
        None => Ok(body.to_vec()),
    }
}

/// A chunked body's bytes; None where it breaks off.
fn dechunk(mut b: &[u8]) -> Option<Vec<u8>> {
    let mut out = Vec::new();
    loop {
        let line_end = b.windows(2).position(|w| w == b"\r\n")?;
        let size_text = std::str::from_utf8(&b[..line_end]).ok()?;
        let size = usize::from_str_radix(size_text.split(';').next()?.trim(), 16).ok()?;
        b = &b[line_end + 2..];
        if size == 0 {
            return Some(out);
        }
        out.extend_from_slice(b.get(..size)?);
        b = b.get(size + 2..)?;
    }
}
