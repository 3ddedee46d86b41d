//! The protocol-2 services of one leg, as the plant, the runner and any recorder
//! open them.

use iceoryx2::prelude::*;
use quadleg_msgs::names::{LegName, Services};
use quadleg_msgs::settings::realtime::{COMMAND_BUFFER, MAX_NODES, STATE_BUFFER};
use quadleg_msgs::{JointCommand, JointState};

use crate::error::SetupError;
use crate::node::service_name;

type S = ipc::Service;

/// A leg's three protocol-2 services, opened (or created) with the settings of
/// `docs/ipc.md`: the plant, the runner and any recorder open them here.
pub struct RealTimeServices {
    pub states: iceoryx2::service::port_factory::publish_subscribe::PortFactory<S, JointState, ()>,
    pub commands:
        iceoryx2::service::port_factory::publish_subscribe::PortFactory<S, JointCommand, ()>,
    pub wake: iceoryx2::service::port_factory::event::PortFactory<S>,
    pub names: Services,
}

impl RealTimeServices {
    pub fn open(node: &Node<S>, leg: &LegName) -> Result<Self, SetupError> {
        let names = Services::of(leg);
        let states = node
            .service_builder(&service_name(&names.rt_state)?)
            .publish_subscribe::<JointState>()
            .max_nodes(MAX_NODES)
            .max_subscribers(MAX_NODES)
            .subscriber_max_buffer_size(STATE_BUFFER)
            .open_or_create()
            .map_err(SetupError::of("cannot open", &names.rt_state))?;
        let commands = node
            .service_builder(&service_name(&names.rt_command)?)
            .publish_subscribe::<JointCommand>()
            .max_nodes(MAX_NODES)
            .max_publishers(MAX_NODES)
            .subscriber_max_buffer_size(COMMAND_BUFFER)
            .open_or_create()
            .map_err(SetupError::of("cannot open", &names.rt_command))?;
        let wake = node
            .service_builder(&service_name(&names.rt_wake)?)
            .event()
            .max_nodes(MAX_NODES)
            .open_or_create()
            .map_err(SetupError::of("cannot open", &names.rt_wake))?;
        Ok(Self {
            states,
            commands,
            wake,
            names,
        })
    }
}
