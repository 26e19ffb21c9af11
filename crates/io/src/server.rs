//! The PLC's side of the link: a Modbus TCP server over one bank of holding registers,
//! answering as an S7-1200's `MB_SERVER` does for the function codes SDU uses (3 read
//! holding registers, 6 write single register, 16 write multiple registers; others get
//! the "illegal function" exception, addresses beyond the bank "illegal data address").
//!
//! Why here: the HIL server (`sdu hil serve`) puts the twin behind it, and the link tests
//! stand it in for the PLC; both need the same server, and the faults a real link has
//! (a stalled PLC, exception responses) injected on purpose ([`LinkFaults`]).

use std::future::Future;
use std::net::SocketAddr;
use std::pin::Pin;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;
use tokio::net::TcpListener;
use tokio_modbus::prelude::{ExceptionCode, Request, Response};
use tokio_modbus::server::tcp::{Server, accept_tcp_connection};

/// Faults the server injects into its answers (all off by default).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LinkFaults {
    /// Delay every answer by this long (a stalled PLC).
    pub stall: Option<Duration>,
    /// Answer every request with this exception.
    pub exception: Option<ExceptionCode>,
}

/// One write request a bank received: its first register and the words.
pub type Write = (u16, Vec<u16>);

/// The register bank, shared between the server and its owner (the twin, a test).
#[derive(Clone, Debug)]
pub struct RegisterBank {
    regs: Arc<Mutex<Vec<u16>>>,
    faults: Arc<Mutex<LinkFaults>>,
    /// Every write (first register, words) since [`RegisterBank::log_writes`], if on.
    writes: Arc<Mutex<Option<Vec<Write>>>>,
}

impl Default for RegisterBank {
    fn default() -> Self {
        Self::new(65536)
    }
}

impl RegisterBank {
    /// A bank of `len` registers, all zero.
    pub fn new(len: usize) -> Self {
        Self {
            regs: Arc::new(Mutex::new(vec![0; len.min(65536)])),
            faults: Arc::new(Mutex::new(LinkFaults::default())),
            writes: Arc::new(Mutex::new(None)),
        }
    }

    /// Keep every write from now on (`true`) or stop keeping them: a test sees each frame a
    /// client wrote, not only the last one, however slowly it polls.
    pub fn log_writes(&self, on: bool) {
        *self.writes.lock().unwrap_or_else(PoisonError::into_inner) = on.then(Vec::new);
    }

    /// The writes kept since the last call (first register, words), oldest first.
    pub fn take_writes(&self) -> Vec<Write> {
        let mut g = self.writes.lock().unwrap_or_else(PoisonError::into_inner);
        g.as_mut().map(std::mem::take).unwrap_or_default()
    }

    fn logged(&self, start: u16, words: &[u16]) {
        let mut g = self.writes.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(log) = g.as_mut() {
            log.push((start, words.to_vec()));
        }
    }

    /// Run `f` on the registers (a poisoned lock is taken over: the registers are plain data).
    pub fn with<T>(&self, f: impl FnOnce(&mut [u16]) -> T) -> T {
        let mut g = self.regs.lock().unwrap_or_else(PoisonError::into_inner);
        f(&mut g)
    }

    /// The faults injected from now on.
    pub fn set_faults(&self, faults: LinkFaults) {
        *self.faults.lock().unwrap_or_else(PoisonError::into_inner) = faults;
    }

    fn faults(&self) -> LinkFaults {
        *self.faults.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn answer(&self, req: Request<'static>) -> Result<Response, ExceptionCode> {
        let range = |addr: u16, n: usize, len: usize| {
            let a = usize::from(addr);
            (n > 0 && a + n <= len).then_some(a..a + n)
        };
        if let Request::WriteMultipleRegisters(addr, values) = &req {
            self.logged(*addr, values);
        } else if let Request::WriteSingleRegister(addr, v) = &req {
            self.logged(*addr, &[*v]);
        }
        self.with(|regs| match req {
            Request::ReadHoldingRegisters(addr, cnt) => {
                if cnt > crate::map::MAX_READ_REGISTERS {
                    return Err(ExceptionCode::IllegalDataValue);
                }
                let r = range(addr, usize::from(cnt), regs.len())
                    .ok_or(ExceptionCode::IllegalDataAddress)?;
                Ok(Response::ReadHoldingRegisters(regs[r].to_vec()))
            }
            Request::WriteSingleRegister(addr, v) => {
                let r = range(addr, 1, regs.len()).ok_or(ExceptionCode::IllegalDataAddress)?;
                regs[r.start] = v;
                Ok(Response::WriteSingleRegister(addr, v))
            }
            Request::WriteMultipleRegisters(addr, values) => {
                let r = range(addr, values.len(), regs.len())
                    .ok_or(ExceptionCode::IllegalDataAddress)?;
                regs[r].copy_from_slice(&values);
                Ok(Response::WriteMultipleRegisters(addr, values.len() as u16))
            }
            _ => Err(ExceptionCode::IllegalFunction),
        })
    }
}

struct BankService(RegisterBank);

type Answer = Pin<Box<dyn Future<Output = Result<Response, ExceptionCode>> + Send>>;

impl tokio_modbus::server::Service for BankService {
    type Request = Request<'static>;
    type Response = Response;
    type Exception = ExceptionCode;
    type Future = Answer;

    fn call(&self, req: Self::Request) -> Self::Future {
        let bank = self.0.clone();
        let faults = bank.faults();
        Box::pin(async move {
            if let Some(d) = faults.stall {
                tokio::time::sleep(d).await;
            }
            if let Some(code) = faults.exception {
                return Err(code);
            }
            bank.answer(req)
        })
    }
}

/// Serve `bank` on `listener` until `stop` completes (then the listener closes; the
/// connections end with the runtime that runs them).
pub async fn serve(
    listener: TcpListener,
    bank: RegisterBank,
    stop: impl Future<Output = ()> + Send + Sync + 'static,
) -> std::io::Result<()> {
    let server = Server::new(listener);
    let new_service = move |_addr: SocketAddr| Ok(Some(BankService(bank.clone())));
    let on_connected = |stream, addr| {
        let svc = new_service.clone();
        async move { accept_tcp_connection(stream, addr, svc) }
    };
    server
        .serve_until(&on_connected, |_err| {}, stop)
        .await
        .map(|_| ())
}

/// A server on its own thread and runtime (what `sdu hil serve` and the tests run): serves
/// `bank` on `listener` until [`Background::stop`] (or drop), which also ends every
/// connection.
#[derive(Debug)]
pub struct Background {
    addr: SocketAddr,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<std::io::Result<()>>>,
}

impl Background {
    /// Serve `bank` on `listener` (bound by the caller, so that a bad address is the
    /// caller's error to report).
    pub fn start(listener: std::net::TcpListener, bank: RegisterBank) -> std::io::Result<Self> {
        listener.set_nonblocking(true)?;
        let addr = listener.local_addr()?;
        let (tx, rx) = tokio::sync::oneshot::channel::<()>();
        let thread = std::thread::spawn(move || -> std::io::Result<()> {
            let rt = tokio::runtime::Builder::new_multi_thread()
                .worker_threads(1)
                .enable_all()
                .build()?;
            rt.block_on(async move {
                let listener = TcpListener::from_std(listener)?;
                serve(listener, bank, async move {
                    let _ = rx.await;
                })
                .await
            })
            // Dropping the runtime here ends the connections' tasks: their sockets close.
        });
        Ok(Self {
            addr,
            stop: Some(tx),
            thread: Some(thread),
        })
    }

    /// The address served.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Stop serving and close every connection; the server's own error, if it failed.
    pub fn stop(mut self) -> std::io::Result<()> {
        self.shutdown()
    }

    fn shutdown(&mut self) -> std::io::Result<()> {
        if let Some(tx) = self.stop.take() {
            let _ = tx.send(());
        }
        match self.thread.take().map(std::thread::JoinHandle::join) {
            Some(Ok(r)) => r,
            Some(Err(_)) => Err(std::io::Error::other("the Modbus server thread panicked")),
            None => Ok(()),
        }
    }
}

impl Drop for Background {
    fn drop(&mut self) {
        let _ = self.shutdown();
    }
}
