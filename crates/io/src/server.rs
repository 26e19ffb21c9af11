//! The PLC's side of the link: a Modbus TCP server over one bank of holding registers,
//! answering as an S7-1200's `MB_SERVER` does for the function codes SDU uses (3 read
//! holding registers, 6 write single register, 16 write multiple registers; others get
//! the "illegal function" exception, addresses beyond the bank "illegal data address").
//!
//! Why here: the HIL server (`sdu hil serve`) puts the twin behind it, and the link tests
//! stand it in for the PLC; both need the same server, and the faults a real link has
//! (a stalled PLC, a silent one, exception responses) injected on purpose ([`LinkFaults`]).
//!
//! Lock step ([`RegisterBank::lock_step`]): the bank's owner (the HIL's twin) hears of every
//! connection, every disconnection and every write that completes the output image, and the
//! server answers such a write only once the owner has advanced the twin. The controller's
//! next read then sees the plant one controller tick later, whatever the machine's load: the
//! two sides run on one simulated clock over real TCP, and a test that judges them judges
//! the code, not the host.

use std::future::Future;
use std::net::SocketAddr;
use std::pin::Pin;
use std::sync::mpsc;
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
    /// Answer every request with this exception (see `exception_on_reads_only`).
    pub exception: Option<ExceptionCode>,
    /// The exception only on reads; writes are served (a PLC whose input area is blocked).
    pub exception_on_reads_only: bool,
    /// Answer nothing while set (a PLC that stopped serving): each request waits until the
    /// fault is cleared and is answered then, too late for a client's timeout.
    pub silent: bool,
}

/// What the owner of a bank in lock step hears from the server ([`RegisterBank::lock_step`]).
#[derive(Debug)]
pub enum BankEvent {
    /// A client connected.
    Connected,
    /// A client's connection ended.
    Disconnected,
    /// A write that reaches the output image's last register was applied to the bank; the
    /// server answers it once `done` is sent (or dropped).
    ImageWritten {
        /// Send (or drop) to let the server answer.
        done: tokio::sync::oneshot::Sender<()>,
    },
}

#[derive(Debug)]
struct Gate {
    last_register: u16,
    events: mpsc::Sender<BankEvent>,
}

/// One write request a bank received: its first register and the words.
pub type Write = (u16, Vec<u16>);

/// The register bank, shared between the server and its owner (the twin, a test).
#[derive(Clone, Debug)]
pub struct RegisterBank {
    regs: Arc<Mutex<Vec<u16>>>,
    faults: Arc<Mutex<LinkFaults>>,
    gate: Arc<Mutex<Option<Gate>>>,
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
            gate: Arc::new(Mutex::new(None)),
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

    /// Put the bank in lock step with its owner (module docs): from now on every connection,
    /// disconnection and write reaching register `last_register` (the output image's last)
    /// is reported on the returned channel, and such a write is answered only once the owner
    /// lets it go. A second call replaces the first.
    pub fn lock_step(&self, last_register: u16) -> mpsc::Receiver<BankEvent> {
        let (tx, rx) = mpsc::channel();
        *self.gate.lock().unwrap_or_else(PoisonError::into_inner) = Some(Gate {
            last_register,
            events: tx,
        });
        rx
    }

    /// Tell the lock-step owner, if any; the receiver that `done` waits on when asked.
    fn notify(&self, event: impl FnOnce() -> BankEvent) {
        if let Some(g) = self
            .gate
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .as_ref()
        {
            // An owner that has gone (the twin's run is over) no longer holds anything up.
            let _ = g.events.send(event());
        }
    }

    /// Whether a write of `count` registers from `addr` completes the output image.
    fn completes_image(&self, addr: u16, count: usize) -> bool {
        self.gate
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .as_ref()
            .is_some_and(|g| {
                let (a, n) = (usize::from(addr), count);
                n > 0 && (a..a + n).contains(&usize::from(g.last_register))
            })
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

impl BankService {
    fn new(bank: RegisterBank) -> Self {
        bank.notify(|| BankEvent::Connected);
        Self(bank)
    }
}

impl Drop for BankService {
    fn drop(&mut self) {
        self.0.notify(|| BankEvent::Disconnected);
    }
}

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
            if faults.silent {
                // Poll the fault: the answer goes out when it is cleared (long after any
                // client's timeout), or never if the connection ends first.
                while bank.faults().silent {
                    tokio::time::sleep(Duration::from_millis(1)).await;
                }
            }
            let is_write = matches!(
                req,
                Request::WriteSingleRegister(..) | Request::WriteMultipleRegisters(..)
            );
            if let Some(code) = faults.exception
                && !(is_write && faults.exception_on_reads_only)
            {
                return Err(code);
            }
            let written = match &req {
                Request::WriteSingleRegister(a, _) => Some((*a, 1)),
                Request::WriteMultipleRegisters(a, v) => Some((*a, v.len())),
                _ => None,
            };
            let answer = bank.answer(req)?;
            if let Some((a, n)) = written
                && bank.completes_image(a, n)
            {
                let (done, wait) = tokio::sync::oneshot::channel();
                bank.notify(|| BankEvent::ImageWritten { done });
                // Answered once the owner has advanced (or has gone: the sender dropped).
                let _ = wait.await;
            }
            Ok(answer)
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
    let new_service = move |_addr: SocketAddr| Ok(Some(BankService::new(bank.clone())));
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
